/* Broken: each kernel waits for the other's first value before it sends its own. */
#include "hls/hls.h"
CHANNEL(int4, ping, 4);
CHANNEL(int4, pong, 4);

__kernel void left(int n) {
  for (int i = 0; i < n; i++) {
    const int4 v = READ_CHANNEL(pong);
    WRITE_CHANNEL(ping, v + 1);
  }
}

__kernel void right(int n) {
  for (int i = 0; i < n; i++) {
    const int4 v = READ_CHANNEL(ping);
    WRITE_CHANNEL(pong, v + 1);
  }
}
