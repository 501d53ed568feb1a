# OpenCL built-ins from PoCL's library on every build, against values worked out by hand.
kernel: ../kernels/sdk/builtins.cl
buffers:
  in:  {type: int, count: 64, fill: ramp}
  out: {type: int, count: 512}
launches:
  - {kernel: builtins, args: {in: in, out: out, n: 64}}
expect: {out: expected/builtins_out.bin}
