# The positions-only observation of a robot (DESIGN §5) at one control step.
Header header
uint32 episode      # episode index since the simulator started
uint32 step         # control step within the episode (0 = right after reset)
float64[] positions # layout documented in include/copycat/sim/<robot>.h
