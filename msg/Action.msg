# An action for one control step (raw values; the simulator clips to the bounds only if
# configured to).
Header header
uint32 episode
uint32 step       # the observation step this action answers
float64[] action
string source     # who produced it (policy checksum, "expert", ...); not recorded in bags
