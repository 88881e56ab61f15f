# Settings that made this scan: synth-ct -c synth_ct.yaml -o FOLDER reproduces it.
# synthetic CT scan of a sand pack
synth_ct:
  seed: 1  # >= 0; random seed; the same seed gives identical files
  size: [128, 128, 128]  # voxels; in [8, 2048]; image size along x, y, z
  voxel_size: 4e-05  # m; > 0; edge of a cubic voxel
  grain_count: 200  # in [1, 100000]; grains placed in the box
  mean_diameter: 0.00088  # m; > 0; median equal-volume diameter
  diameter_spread: 0.1  # in [0, 1]; standard deviation of ln(d)
  elongation: 0.78  # in (0.2, 1]; mean b/a
  flatness: 0.82  # in (0.2, 1]; mean c/b
  axis_ratio_spread: 0.06  # in [0, 0.3]; sd of b/a and c/b
  roughness: 0.11  # in [0, 0.4]; sd of the log-radius perturbation
  spectral_exponent: 2.8  # in [0, 8]; C_l ~ l^-nu
  max_degree: 10  # in [2, 40]; highest spherical-harmonic degree
  contact_overlap: 0.05  # in [0, 0.3]; packing overlap, fraction of the radius sum
  pore_level: 0.22  # in [0, 1]; pore intensity, fraction of 65535
  solid_level: 0.66  # in [0, 1]; grain intensity, fraction of 65535
  grain_level_spread: 0.02  # in [0, 0.5]; grain-to-grain intensity sd
  blur: 0.8  # voxels; in [0, 5]; point-spread function sd
  noise: 0.035  # in [0, 0.5]; noise sd, fraction of 65535
  drift: 0.05  # in [-0.5, 0.5]; relative intensity change along z
  cupping: 0.04  # in [0, 0.5]; relative dip at the axis
  supersampling: 2  # in [1, 6]; sub-samples per voxel edge
  min_diameter: 0  # m; >= 0; smallest grain diameter, redrawn below (0: none)
  max_diameter: 0  # m; >= 0; largest grain diameter, redrawn above (0: none)
  shell_fraction: 0  # in [0, 1]; fraction of the grains that are hollow shells
  shell_thickness: 0.25  # in [0.02, 0.95]; shell wall, fraction of the grain radius
  shell_opening: 0  # in [0, 0.9]; fraction of each shell cut away by a plane
  pores_per_grain: 0  # in [0, 50]; mean intragranular pores per grain (Poisson)
  pore_radius: 0.1  # in (0, 0.5]; median pore radius, fraction of the grain radius
  pore_radius_spread: 0.3  # in [0, 1]; standard deviation of ln(pore radius)
  dust_count: 0  # in [0, 1000000]; dust fragments added to the grains
  dust_min_diameter: 8e-05  # m; > 0; smallest dust diameter
  dust_max_diameter: 0.00016  # m; > 0; largest dust diameter
