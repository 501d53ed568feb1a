# The host writes 40 values into a host pipe and reads 40 back: each one plus one.
kernel: ../kernels/sdk/host_pipe_loopback.cl
buffers:
  input: {type: int, count: 40, fill: ramp}
  out:   {type: int, count: 40}
host_pipes:
  from_host: {from: input}
  to_host:   {into: out}
launches:
  - {kernel: loopback, args: {from_host: from_host, to_host: to_host, n: 40}}
