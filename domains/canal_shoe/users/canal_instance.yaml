name: canal_instance
description: Canal's shipped instance leaves every preference unknown (p_speed = tl_unknown, p_information_providing = ip_unknown)
speed: tl_unknown
information: ip_unknown
