# num_simd_work_items(4): the model issues four work-items a cycle (tests/model/
# sdk_model_timing_test.cpp: global / 4 + the pipeline's latency once).
kernel: ../kernels/sdk/simd_scale.cl
buffers:
  input: {type: int, count: 256, fill: {random: {seed: 4, min: -1000, max: 1000}}}
  out:   {type: int, count: 256}
launches:
  - {kernel: simd_scale, args: {in: input, out: out, k: 7}, global: [256], local: [32]}
