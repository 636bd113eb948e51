# a free-joint model in skater_sim's key names (as identify_friction writes it); used by the
# launch-file check of real_rig.launch friction_file:=...
free_joint/coulomb_torque: 4.0e-4
free_joint/static_torque: 5.0e-4
free_joint/damping: 2.0e-5
