# dagger_node's ~progress: after every round (and every budget change).
Header header
int32 round
int64 queries_used
int64 budget
int64 dataset_windows
string checkpoint
string status
