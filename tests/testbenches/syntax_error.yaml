# A kernel file with a syntax error: the compiler's diagnostic, exit status 1.
kernel: ../kernels/sdk/syntax_error.cl
launches: []
