# The paper's dead ends: the U-shaped enclosure of Figs. 6-7 and the three dead ends of Figs. 8-9, with and
# without the escape layer, over the exponent n of the modified repulsion and eight seeds.
#   robpath sweep experiments/dead_ends.sweep.yaml --out results/dead-ends
sweep: 1
scenarios: [../scenarios/fig6_u_enclosure.yaml, ../scenarios/dead_ends.yaml]
techniques: [modified, modified-escape]
seeds: {first: 0, count: 8}
vary:
  field.n: [0.5, 1, 2, 3]
max_steps: 6000
