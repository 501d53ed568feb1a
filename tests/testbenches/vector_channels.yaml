# float4 and int8 values through channels.
kernel: ../kernels/sdk/vector_channels.cl
buffers:
  f_in:  {type: float4, count: 12, fill: {ramp: {start: 0, step: 0.25}}}
  v_in:  {type: int8, count: 12, fill: {random: {seed: 11, min: -50, max: 50}}}
  f_out: {type: float4, count: 12}
  v_out: {type: int8, count: 12}
launches:
  - {kernel: send, args: {f: f_in, v: v_in, n: 12}}
  - {kernel: receive, args: {f: f_out, v: v_out, n: 12}, queue: 1}
