"""What the simulator backends and the envs share, below both.

The step's events and outcomes and the simulator fault (:mod:`~sumo_acl.sim.events`), the
contact rule (:mod:`~sumo_acl.sim.contact`), the EV's physics (:mod:`~sumo_acl.sim.physics`),
the starting-scene draws (:mod:`~sumo_acl.sim.placement`) and the hard-braking measure
(:mod:`~sumo_acl.sim.braking`). The backends import these and never ``sumo_acl.envs``; the
envs import these and the backends: imports run one way.
"""
