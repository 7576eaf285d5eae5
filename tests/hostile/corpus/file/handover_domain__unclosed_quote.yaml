domain: "x
kind: symbolic
