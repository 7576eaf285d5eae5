domain: café
