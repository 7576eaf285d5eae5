"""PPDDL in and out: read the IPPC subset of PPDDL into tamp's YAML, write a tamp domain as PPDDL."""
