# A kernel calling an HDL library function, run from the function's C model. out[i] is the
# number of set bits of 37 i + 5 (expected/hdl_function_out.bin).
kernel: ../kernels/sdk/hdl_function.cl
c_models: [../kernels/sdk/my_rtl_popcount_model.cl]
buffers:
  input: {type: int, count: 64, fill: {ramp: {start: 5, step: 37}}}
  out:   {type: int, count: 64}
launches:
  - {kernel: counter, args: {in: input, out: out, n: 64}}
expect: {out: expected/hdl_function_out.bin}
