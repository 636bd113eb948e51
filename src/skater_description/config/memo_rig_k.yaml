# The memo's printed k_ij for the LYMPH rig (UCB/ERL M91/35, section 4.1), kg m^2.
# An optional alternative to the URDF-derived model, so that the memo's own curves can be
# reproduced. Not reproducible from the memo's data as a pinned rig: see doc/model.md.
source: "Walsh & Sastry 1991, sec. 4.1 (as printed)"
k: {k11: 0.013825, k12: -0.00624, k13: -0.002176, k22: 0.023575, k23: -0.00624, k33: 0.013825}
