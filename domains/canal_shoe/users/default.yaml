name: default
description: a person who wants medium speed and to be told what comes next
speed: med
information: ip_always
