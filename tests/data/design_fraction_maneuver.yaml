name: design_fraction
duration: 5
initial: {u_design_fraction: 0.8}
