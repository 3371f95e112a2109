# sim_node's health, published on ~status after every step and on every change.
Header header
string mode               # lockstep or realtime
bool paused
uint32 episode
uint32 step
uint64 steps_total        # control steps taken since start
uint64 missed_ticks       # realtime: ticks that found no action for the previous observation
uint64 overruns           # realtime: ticks this node itself was a period or more late for
uint64 duplicate_actions  # actions for a step that already had one (ignored)
uint64 rejected_actions   # wrong length, non-finite values, stale step (ignored)
uint64 action_timeouts    # lockstep: waits that exceeded ~action_timeout_s
string last_error
# Reaction time: observation k published -> its action arrived, since start (1 us bins).
uint64 reaction_samples
float64 reaction_p50_us
float64 reaction_p99_us
float64 reaction_max_us
