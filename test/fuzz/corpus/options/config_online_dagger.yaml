# DAgger (keys: copycat::il::DaggerOptions, include/copycat/il/dagger.h). Round 0 trains the
# learner on the offline demonstrations with its own config (config/methods/<learner>.yaml);
# then `rounds` rounds of beta-mixture rollouts labelled by the expert, `queries` in all.
dagger:
  learner: bc_oh
  queries: 1000
  rounds: 5
  initial_iterations: 0
  round_iterations: 5000
  beta_schedule: exponential
  beta0: 0.0
  beta_decay: 0.5
  seed: 0
