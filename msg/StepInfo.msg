# The outcome of one control step.
Header header
uint32 episode
uint32 step        # the step that produced this outcome (1 = first action of the episode)
float64 reward     # scaled by the protocol (paper: / gym frame skip)
bool terminated    # the robot's termination rule fired
bool truncated     # the episode limit was reached, or the physics went unstable
