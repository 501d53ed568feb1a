# Every construct of tests/kernels/sdk/dialect.cl run at once: the legacy *_altera spellings, an
# io("sensor0") channel fed from a buffer, an autorun stage with a helper's __local array, a
# struct payload, float4 and int8 channels, a polling consumer beside blocking reads, a channel
# array, a SIMD NDRange kernel with reqd_work_group_size, and a host-pipe loopback.
kernel: ../kernels/sdk/dialect.cl
buffers:
  sensor:   {type: int, count: 32, fill: ramp}
  vec_in:   {type: float4, count: 32, fill: {random: {seed: 3, min: -8, max: 8}}}
  wide_in:  {type: int8, count: 32, fill: {ramp: {start: -5, step: 3}}}
  polled:   {type: uint, count: 32, fill: {random: {seed: 9, min: 0, max: 100000}}}
  out:      {type: float, count: 32}
  out_ints: {type: int, count: 32}
  drained:  {type: uint, count: 32}
  scale_in: {type: float, count: 128, fill: {random: {seed: 5, min: -1, max: 1}}}
  scaled:   {type: float, count: 128}
  pipe_in:  {type: int4, count: 16, fill: ramp}
  pipe_out: {type: int4, count: 16}
io_channels:
  sensor0: {from: sensor}
host_pipes:
  from_host: {from: pipe_in}
  to_host:   {into: pipe_out}
launches:
  - {kernel: vector_source, args: {in: vec_in, ins: wide_in, n: 32}, queue: 0}
  - {kernel: poller, args: {out: out, out_ints: out_ints, n: 32}, queue: 1}
  - {kernel: feeder, args: {in: polled, n: 32}, queue: 2}
  - {kernel: drain, args: {out: drained, n: 32}, queue: 3}
  - {kernel: scale, args: {in: scale_in, out: scaled, k: 2.5}, global: [128], local: [64], queue: 4}
  - {kernel: loopback, args: {from_host: from_host, to_host: to_host, n: 16}, global: [1], queue: 5}
