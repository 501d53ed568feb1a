# A channel written by two kernels: aoc refuses it, and so does every build (exit status 1).
kernel: ../kernels/sdk/two_writers.cl
buffers:
  out: {type: int, count: 8}
launches:
  - {kernel: first_writer, args: {n: 4}}
  - {kernel: second_writer, args: {n: 4}, queue: 1}
  - {kernel: reader, args: {out: out, n: 8}, queue: 2}
