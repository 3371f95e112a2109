# gym's full observation of a robot (what the expert acts on) at one control step.
Header header
uint32 episode
uint32 step
float64[] observation  # layout documented in include/copycat/sim/<robot>.h
