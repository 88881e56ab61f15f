# A synthetic micro-CT scan that looks like a real one (issue 17): a wide log-normal size
# distribution from dust fragments 2-4 voxels across to grains ~150 voxels across, hollow and
# broken shells (as in shelly carbonate sands), pores inside grains, partial-volume blur and
# noise. Made to try segment and edt-build on hard input; everything is seeded, so the same
# file gives the same scan:  synth-ct -c configs/synth_real.yaml -o out/synth_real
# Lengths are in metres; any voxel_size works if the lengths are scaled with it.
synth_ct:
  seed: 17
  size: [300, 300, 300]
  voxel_size: 10e-6
  grain_count: 460
  mean_diameter: 0.26e-3     # median, 26 voxels
  diameter_spread: 0.55      # sd of ln(d)
  min_diameter: 60e-6        # 6 voxels; smaller draws are redrawn
  max_diameter: 1.8e-3       # 180 voxels
  contact_overlap: 0.05
  shell_fraction: 0.12
  shell_thickness: 0.25
  shell_opening: 0.3
  pores_per_grain: 1.5
  pore_radius: 0.1
  pore_radius_spread: 0.4
  dust_count: 340
  dust_min_diameter: 20e-6   # 2 voxels
  dust_max_diameter: 40e-6   # 4 voxels
  blur: 0.9
  noise: 0.04
  supersampling: 2
