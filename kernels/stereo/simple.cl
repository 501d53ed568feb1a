/* The seed's "simple" design (paper 4.2): one polarity aggregator holding both cameras' pixel
 * memories, invoked once per packet per camera (`scr`), output ended by -1. Events are 4 ints
 * (t, x, y, p); aggregated events 4 ints (t, x, y, acc). */
#include "hls/hls.h"
#include "stereo/stereo_config.h"
#include "stereo/deadline_scan.h"

#define FRAME_PIXELS (IMG_W * IMG_H)

PERSISTENT_ARRAY(int, rpol, NUM_SCR * FRAME_PIXELS);
PERSISTENT_ARRAY(int, rtime, NUM_SCR * FRAME_PIXELS);
PERSISTENT_ARRAY(int, lastTs, NUM_SCR);

/* Every pixel of camera `scr` whose newest event is older than `thr` leaves the memory as an
 * aggregated event, in row-major order: the per-event full-frame deadline scan. The unrolled x
 * loop checks a whole row at once (the comparators the paper spends its area on); only a row
 * with an expired pixel pays for the emission loop, one pixel per iteration. */
int expireOlderThan(int scr, int thr, __global int* restrict out, int lpe, STATE_PTR int* rpol,
                    STATE_PTR int* rtime) {
  const int base = scr * FRAME_PIXELS;
  for (int y = 0; y < IMG_H; y++) {
    /* Only a row with an expired pixel pays for the emission loop, one pixel per iteration. */
    if (!rowHasExpired(rtime, base + y * IMG_W, thr)) continue;
    for (int x = 0; x < IMG_W; x++) {
      const int i = base + y * IMG_W + x;
      if (rtime[i] < thr) {
        out[lpe * EVENT_STRIDE + 0] = rtime[i];
        out[lpe * EVENT_STRIDE + 1] = x;
        out[lpe * EVENT_STRIDE + 2] = y;
        out[lpe * EVENT_STRIDE + 3] = rpol[i];
        lpe++;
        rpol[i] = 0;
        rtime[i] = EMPTY_TIME;
      }
    }
  }
  return lpe;
}

int onEvent(int scr, int ts, int x, int y, int pol, int thr, __global int* restrict out, int lpe,
            STATE_PTR int* rpol, STATE_PTR int* rtime) {
  lpe = expireOlderThan(scr, thr, out, lpe, rpol, rtime);
  const int i = scr * FRAME_PIXELS + y * IMG_W + x;
  rpol[i] += pol;
  rtime[i] = ts;
  return lpe;
}

__kernel void polarityAggregatorOpenCLBlock(__global const int* restrict buffer, int size,
                                            int aggregationTime, __global int* restrict out,
                                            int scr, int initialize, int flush) {
  KERNEL_MEMORY(int, rpol, NUM_SCR * FRAME_PIXELS);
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
  int previousTs = lastTs[scr];
  for (int i = 0; i < size; i++) {
    const int ts = buffer[i * EVENT_STRIDE + 0];
    const int x = buffer[i * EVENT_STRIDE + 1];
    const int y = buffer[i * EVENT_STRIDE + 2];
    const int pol = buffer[i * EVENT_STRIDE + 3];
    followEpoch(scr, ts, previousTs, rtime);
    previousTs = ts;
    lpe = onEvent(scr, ts, x, y, pol, ts - aggregationTime, out, lpe, rpol, rtime);
  }
  lastTs[scr] = previousTs;
  /* End of stream: every occupied pixel is older than EMPTY_TIME. */
  if (flush == 1) lpe = expireOlderThan(scr, EMPTY_TIME, out, lpe, rpol, rtime);
  out[lpe * EVENT_STRIDE + 0] = END_MARK;
}
