# A non-blocking poller beside a blocking reader, fed by one source.
kernel: ../kernels/sdk/polling_consumer.cl
buffers:
  input:       {type: int, count: 20, fill: {random: {seed: 3, min: 0, max: 100}}}
  polled_sum:  {type: int, count: 1}
  blocked_sum: {type: int, count: 1}
launches:
  - {kernel: source, args: {in: input, n: 20}}
  - {kernel: poller, args: {out: polled_sum, n: 20}, queue: 1}
  - {kernel: waiter, args: {out: blocked_sum, n: 20}, queue: 2}
