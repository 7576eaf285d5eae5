# expect: must be a mapping
- domain: mini
- kind: symbolic
