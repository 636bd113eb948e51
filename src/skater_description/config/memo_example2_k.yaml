# The memo's second example (App. D): symmetric planar skater, three 10 kg 1 m square tubes,
# free-floating. k_ij as printed, kg m^2. See doc/model.md for which assumptions reproduce them.
source: "Walsh & Sastry 1991, App. D (as printed)"
k: {k11: 6.92, k12: -5.0, k13: 3.31, k22: 5.25, k23: -5.0, k33: 6.92}
