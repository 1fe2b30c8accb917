fruit:
  radius_mean: .nan
