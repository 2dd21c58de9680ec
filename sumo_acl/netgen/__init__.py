"""Programmatic junction networks: a spec, SUMO plain XML, netconvert, routes and config."""

from sumo_acl.netgen.build import NetworkFiles, check_network_files, generate, network_files
from sumo_acl.netgen.spec import ArmSpec, JunctionSpec, Movement, load_spec, movements

__all__ = [
    "ArmSpec",
    "JunctionSpec",
    "Movement",
    "NetworkFiles",
    "check_network_files",
    "generate",
    "load_spec",
    "movements",
    "network_files",
]
