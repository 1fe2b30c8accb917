type: orchard
orchard: {rows: 2, trees_per_row: 3}
fruit: {radius_mean: 0.04}
fruit.max_pickable=5
