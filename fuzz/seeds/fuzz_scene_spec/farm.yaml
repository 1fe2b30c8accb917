type: farm
farm: {tiers: 2}
