name: slow_quiet
description: wants slow motions and never to be told
speed: low
information: ip_never
