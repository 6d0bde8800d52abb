int32 from
int32 to
bool loop_closure
float64[36] information        # 6x6 information matrix, row-major (translation first, then rotation)
float64 dopt                   # the edge's D-optimality (the paper's equation 2, n = 6)
