# The reduced inertia coefficients k_ij of the planar skater (Walsh & Sastry 1991, Prop. 2),
# kg m^2, and the situation they were computed for.
string MODE_PINNED=pinned
string MODE_FREE=free
string mode
float64 k11
float64 k12
float64 k13
float64 k22
float64 k23
float64 k33
