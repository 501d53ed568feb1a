/* The seed's "combined" design (paper 4.4): one invocation per packet holding both cameras'
 * events in the canonical order, 3 ints per event (t, x | y << 16, (p + 1) | camera << 8), and
 * pixel memories packed in fewer bytes (16-bit sums). Aggregated events are 4 ints
 * (t, x | y << 16, acc, camera), ended by -1. */
#include "hls/hls.h"
#include "stereo/stereo_config.h"
#include "stereo/deadline_scan.h"

#define FRAME_PIXELS (IMG_W * IMG_H)

PERSISTENT_ARRAY(short, rpol, NUM_SCR * FRAME_PIXELS);
PERSISTENT_ARRAY(int, rtime, NUM_SCR * FRAME_PIXELS);
PERSISTENT_ARRAY(int, lastTs, NUM_SCR);

int expireOlderThan(int scr, int thr, __global int* restrict out, int lpe, STATE_PTR short* rpol,
                    STATE_PTR int* rtime) {
  const int base = scr * FRAME_PIXELS;
  for (int y = 0; y < IMG_H; y++) {
    /* Only a row with an expired pixel pays for the emission loop, one pixel per iteration. */
    if (!rowHasExpired(rtime, base + y * IMG_W, thr)) continue;
    for (int x = 0; x < IMG_W; x++) {
      const int i = base + y * IMG_W + x;
      if (rtime[i] < thr) {
        out[lpe * AGG_STRIDE + 0] = rtime[i];
        out[lpe * AGG_STRIDE + 1] = PACK_XY(x, y);
        out[lpe * AGG_STRIDE + 2] = rpol[i];
        out[lpe * AGG_STRIDE + 3] = scr;
        lpe++;
        rpol[i] = 0;
        rtime[i] = EMPTY_TIME;
      }
    }
  }
  return lpe;
}

__kernel void combinedAggregatorOpenCLBlock(__global const int* restrict buffer, int size,
                                            int aggregationTime, __global int* restrict out,
                                            int initialize, int flush) {
  KERNEL_MEMORY(short, rpol, NUM_SCR * FRAME_PIXELS);
  KERNEL_MEMORY(int, rtime, NUM_SCR * FRAME_PIXELS);
  KERNEL_MEMORY(int, lastTs, NUM_SCR);
  if (initialize == 1) {
    for (int i = 0; i < NUM_SCR * FRAME_PIXELS; i++) {
      rpol[i] = 0;
      rtime[i] = EMPTY_TIME;
    }
    for (int i = 0; i < NUM_SCR; i++) lastTs[i] = 0;
  }
  int lpe = 0;
  for (int i = 0; i < size; i++) {
    const int ts = buffer[i * PACKED_EVENT_STRIDE + 0];
    const int xy = buffer[i * PACKED_EVENT_STRIDE + 1];
    const int pc = buffer[i * PACKED_EVENT_STRIDE + 2];
    const int scr = UNPACK_CAM(pc);
    followEpoch(scr, ts, lastTs[scr], rtime);
    lastTs[scr] = ts;
    lpe = expireOlderThan(scr, ts - aggregationTime, out, lpe, rpol, rtime);
    const int p = scr * FRAME_PIXELS + UNPACK_Y(xy) * IMG_W + UNPACK_X(xy);
    rpol[p] += UNPACK_P(pc);
    rtime[p] = ts;
  }
  /* End of stream: left camera first. A loop, not two calls: one scan in hardware, not two. */
  if (flush == 1) {
    for (int scr = CAMERA_LEFT; scr < NUM_SCR; scr++)
      lpe = expireOlderThan(scr, EMPTY_TIME, out, lpe, rpol, rtime);
  }
  out[lpe * AGG_STRIDE + 0] = END_MARK;
}
