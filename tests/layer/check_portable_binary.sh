#!/bin/sh
# The installed layer runs on any x86-64-v2 CPU: outside the run-time-dispatched LSTM kernels
# (namespace intentbody::kernels, estimator/lstm_kernels.h) no function of the library holds an
# AVX instruction (a VEX/EVEX mnemonic, v..., or a ymm/zmm register), whatever the build
# machine's CPU. Usage: check_portable_binary.sh OBJDUMP LIBRARY
set -eu
objdump=$1 lib=$2
"$objdump" -d -C --no-show-raw-insn "$lib" | awk '
  /^[0-9a-f]+ <.*>:$/ { fn = $0; next }  # "address <function>:" (names repeat across the ISA files)
  /:\tv[a-z]/ || /%[yz]mm[0-9]/ {
    if (index(fn, "intentbody::kernels::") > 0) { if (!(fn in k)) { k[fn] = 1; nk++ } }
    else if (!(fn in bad)) { bad[fn] = 1; nb++; print "AVX outside the dispatched kernels: " fn ": " $0 }
  }
  END {
    printf "%d kernel functions use AVX; %d other functions do\n", nk, nb
    if (nk == 0) { print "no AVX kernels found: is this the layer library?"; exit 1 }
    exit nb > 0
  }'
