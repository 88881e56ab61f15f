# A small real-like synthetic micro-CT scan for fast CI tests: the character of
# configs/synth_real.yaml (wide, truncated log-normal sizes from dust 2-4 voxels across to grains
# ~60 voxels across, hollow and broken shells, pores inside grains, blur and noise) in a
# 150^3 box that holds 560 labels (420 grains and shells, 140 dust) and generates in a few seconds.
#   synth-ct -c configs/synth_real_test.yaml -o out/synth_real_test
synth_ct:
  seed: 1717
  size: [150, 150, 150]
  voxel_size: 5e-6
  grain_count: 420
  mean_diameter: 70e-6       # median, 14 voxels
  diameter_spread: 0.55      # sd of ln(d)
  min_diameter: 20e-6        # 4 voxels; smaller draws are redrawn
  max_diameter: 0.45e-3      # 90 voxels
  contact_overlap: 0.05
  shell_fraction: 0.12
  shell_thickness: 0.3
  shell_opening: 0.3
  pores_per_grain: 1.5
  pore_radius: 0.1
  pore_radius_spread: 0.4
  dust_count: 140
  dust_min_diameter: 10e-6   # 2 voxels
  dust_max_diameter: 20e-6   # 4 voxels
  blur: 0.9
  noise: 0.04
  supersampling: 2
