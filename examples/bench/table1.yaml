# Table I of the paper (Ho, Sunberg, Lahijanian, ICRA 2022): the 2D system and the linearized
# unicycle in the three environments, seven planner configurations, 100 runs of 10 s each,
# delta = p_safe = 0.95 and goal bias 0.05 (both from the scene files).
# 6 scenes x 7 configurations x 100 runs x 10 s = 11.7 CPU hours: shard it, e.g. a Slurm array
#   gbt bench examples/bench/table1.yaml --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT \
#       --threads 1 --out-dir table1-$SLURM_ARRAY_TASK_ID
# or GNU parallel
#   parallel gbt bench examples/bench/table1.yaml --shard {}/8 --out-dir table1-{} ::: $(seq 0 7)
# then combine: gbt bench --merge table1-* --out-dir table1
# The baseline is RRBT (planner rrbt); the unicycle scenes are unicycle_env{1,2,3}.yaml
# (system.model: linearized_unicycle). table.md's Speed-up section gives RRBT's median time to the
# first solution over that of belief-SST (W2, 0.2 p_bias) on env2_narrow_passage (ratios below).
name: table1
time: 10
runs: 100
first_seed: 1
cost_times: [1, 2, 5, 10]
scenes:
  - {name: env1_open, file: ../scenes/env1_open.yaml, group: 2D system}
  - {name: env2_narrow_passage, file: ../scenes/env2_narrow_passage.yaml, group: 2D system}
  - {name: env3_block, file: ../scenes/env3_block.yaml, group: 2D system}
  - {name: unicycle_env1, file: ../scenes/unicycle_env1.yaml, group: Linearized unicycle}
  - {name: unicycle_env2, file: ../scenes/unicycle_env2.yaml, group: Linearized unicycle}
  - {name: unicycle_env3, file: ../scenes/unicycle_env3.yaml, group: Linearized unicycle}
configs:
  # RRBT (Bry and Roy 2011) as the paper's baseline; p_bias does not apply to it.
  - {label: RRBT, planner: rrbt, metric: wasserstein}
  - {label: B-RRT (l2), planner: rrt, metric: euclidean, p_bias: 0.0}
  - {label: B-RRT (W2), planner: rrt, metric: wasserstein, p_bias: 0.0}
  - {label: "B-RRT (W2, 0.2 p_bias)", planner: rrt, metric: wasserstein, p_bias: 0.2}
  - {label: B-SST (l2), planner: sst, metric: euclidean, p_bias: 0.0}
  - {label: B-SST (W2), planner: sst, metric: wasserstein, p_bias: 0.0}
  - {label: "B-SST (W2, 0.2 p_bias)", planner: sst, metric: wasserstein, p_bias: 0.2}
ratios:
  - {scene: env2_narrow_passage, baseline: RRBT, config: "B-SST (W2, 0.2 p_bias)"}
