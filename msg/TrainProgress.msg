# trainer_node's ~progress, at every report of il::Train.
Header header
string method
int64 iteration
int64 iterations
float64 bc             # L(F(e), a_t) of the last minibatch
float64 adversary      # L(D(mu, a_t), a_{t-1}) seen by E
float64 kl
float64 test_bc        # held-out squared error of a_t
float64 iterations_per_s
float64 eta_s
bool done
string checkpoint      # the final checkpoint, when done
