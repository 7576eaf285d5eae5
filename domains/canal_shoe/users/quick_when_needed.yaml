name: quick_when_needed
description: wants quick motions; informing is only welcome when it is needed
speed: high
information: ip_wneeded
