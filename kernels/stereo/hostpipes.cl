/* The seed's "host pipes" design (paper 4.3): the aggregator as one long-running kernel reading
 * int4 events (t, x, y, p | camera << 8) from a host pipe and writing aggregated events
 * (t, x | y << 16, acc, camera) to another. Unlike the seed's endless loop, an event with
 * t = -1 flushes both cameras (left first), sends (-1, -1, -1, -1) and ends the kernel. */
#include "hls/hls.h"
#include "stereo/stereo_config.h"
#include "stereo/deadline_scan.h"

#define FRAME_PIXELS (IMG_W * IMG_H)

PERSISTENT_ARRAY(int, rpol, NUM_SCR * FRAME_PIXELS);
PERSISTENT_ARRAY(int, rtime, NUM_SCR * FRAME_PIXELS);
PERSISTENT_ARRAY(int, lastTs, NUM_SCR);

void expireOlderThan(int scr, int thr, HOST_PIPE_OUT(int4, ch_out), STATE_PTR int* rpol,
                     STATE_PTR int* rtime) {
  const int base = scr * FRAME_PIXELS;
  for (int y = 0; y < IMG_H; y++) {
    /* Only a row with an expired pixel pays for the emission loop, one pixel per iteration. */
    if (!rowHasExpired(rtime, base + y * IMG_W, thr)) continue;
    for (int x = 0; x < IMG_W; x++) {
      const int i = base + y * IMG_W + x;
      if (rtime[i] < thr) {
        int4 od = MAKE_INT4(rtime[i], PACK_XY(x, y), rpol[i], scr);
        WRITE_HOST_PIPE(ch_out, &od);
        rpol[i] = 0;
        rtime[i] = EMPTY_TIME;
      }
    }
  }
}

__kernel void polarityAggregatorOpenCLPipe(HOST_PIPE_IN(int4, host_in),
                                           HOST_PIPE_OUT(int4, device_out), int aggregationTime) {
  KERNEL_MEMORY(int, rpol, NUM_SCR * FRAME_PIXELS);
  KERNEL_MEMORY(int, rtime, NUM_SCR * FRAME_PIXELS);
  KERNEL_MEMORY(int, lastTs, NUM_SCR);
  for (int i = 0; i < NUM_SCR * FRAME_PIXELS; i++) {
    rpol[i] = 0;
    rtime[i] = EMPTY_TIME;
  }
  for (int i = 0; i < NUM_SCR; i++) lastTs[i] = 0;
  int4 indata;
  int running = 1;
  while (running) {
    if (READ_HOST_PIPE(host_in, &indata) == 0) {
      if (indata.x == END_MARK) {
        /* Left camera first; a loop, so that the flush is one scan in hardware. */
        for (int scr = CAMERA_LEFT; scr < NUM_SCR; scr++)
          expireOlderThan(scr, EMPTY_TIME, PASS_HOST_PIPE(device_out), rpol, rtime);
        int4 end = MAKE_INT4(END_MARK, END_MARK, END_MARK, END_MARK);
        WRITE_HOST_PIPE(device_out, &end);
        running = 0;
      } else {
        const int scr = UNPACK_CAM(indata.w);
        followEpoch(scr, indata.x, lastTs[scr], rtime);
        lastTs[scr] = indata.x;
        expireOlderThan(scr, indata.x - aggregationTime, PASS_HOST_PIPE(device_out), rpol, rtime);
        const int i = scr * FRAME_PIXELS + indata.z * IMG_W + indata.y;
        rpol[i] += UNPACK_P(indata.w);
        rtime[i] = indata.x;
      }
    }
  }
}
