/* threefold's own design "streaming" (DESIGN 3): the whole pipeline on the device, in the Intel
 * FPGA SDK's own syntax (no portability header). Three single-work-item kernels joined by
 * channels, events in and disparity events out through host pipes:
 *
 *   host --events_in--> aggregate --expired--> order_batches --ordered--> match --disparities_out--> host
 *
 * aggregate      polarity aggregation (eq. 2) of both cameras with O(1) expiry per event: each
 *                camera keeps a ring of (pixel, time) entries in arrival order, so an event only
 *                visits the entries that really expire (an entry is stale when its pixel was hit
 *                again since; it is skipped). Expired pixels leave in time order, the last of
 *                each event's batch flagged.
 * order_batches  puts each batch in row-major order (DESIGN 2.2) through a bitmap of the frame
 *                with per-row word masks: collecting costs one iteration per pixel, emitting one
 *                per pixel plus one per touched word. A batch of one pixel passes straight on.
 * match          level production (eq. 3) and SAD block matching (eq. 4) on zero-padded level
 *                frames, SAD_PARALLEL candidates per iteration; emits (t, x | y << 16, d, SAD).
 *
 * Every kernel runs as one flat loop, one step per iteration, so no inner loop pays its pipeline
 * latency per event. Times are device times (t mod E + E, kernels/stereo/stereo_config.h).
 * The end of the stream is an event with x = END_MARK: every occupied pixel is flushed, left
 * camera first, and the host receives (END_MARK, ring overflows, level events of the left camera,
 * of the right camera). */
#pragma OPENCL EXTENSION cl_intel_channels : enable

#include "stereo/stereo_config.h"

/* Entries each camera's ring holds: the events of the last deadline window (live or stale). */
#ifndef AGG_QUEUE_DEPTH
#define AGG_QUEUE_DEPTH 8192
#endif
/* Candidates computed side by side (a divisor of NUM_DISPARITIES). */
#ifndef SAD_PARALLEL
#define SAD_PARALLEL NUM_DISPARITIES
#endif
#ifndef EXPIRED_DEPTH
#define EXPIRED_DEPTH 64
#endif
#ifndef ORDERED_DEPTH
#define ORDERED_DEPTH 64
#endif

#define FRAME_PIXELS (IMG_W * IMG_H)
#define ROW_WORDS ((IMG_W + 31) / 32)
#define ROW_MASK_WORDS ((IMG_H + 31) / 32)
/* Level frames padded with zeros, so that the window never leaves the array (DESIGN 2.4: a
 * pixel outside the frame reads as 0): B rows above and below; the left frame B columns either
 * side, the right frame B + D - 1 columns on the left (x + dx - d) and B on the right. */
#define PAD_LEFT_X (BLOCK_RADIUS + NUM_DISPARITIES - 1)
#define LEFT_PADDED_W (IMG_W + 2 * BLOCK_RADIUS)
#define RIGHT_PADDED_W (IMG_W + PAD_LEFT_X + BLOCK_RADIUS)
#define PADDED_H (IMG_H + 2 * BLOCK_RADIUS)
#define WINDOW (2 * BLOCK_RADIUS + 1)

/* expired and ordered carry (t, x | y << 16, acc, flags): flags bit 0 the camera, bit 1 the last
 * pixel of its batch. x = END_MARK ends the stream (y: the rings' overflows). */
#define FLAG_LAST 2

channel int4 expired __attribute__((depth(EXPIRED_DEPTH)));
channel int4 ordered __attribute__((depth(ORDERED_DEPTH)));

/* The index of the lowest set bit of a non-zero word. */
int lowest_bit(uint v) { return 31 - clz(v & (0u - v)); }

__attribute__((max_global_work_dim(0)))
__kernel void aggregate(__read_only pipe int4 __attribute__((intel_host_accessible)) events_in,
                        int deadline_us) {
  int rtime[NUM_SCR * FRAME_PIXELS];
  int acc[NUM_SCR * FRAME_PIXELS];
  int2 ring[NUM_SCR * AGG_QUEUE_DEPTH];
  for (int i = 0; i < NUM_SCR * FRAME_PIXELS; i++) {
    rtime[i] = EMPTY_TIME;
    acc[i] = 0;
  }
  int head[NUM_SCR] = {0, 0};
  int count[NUM_SCR] = {0, 0};
  int previous_t[NUM_SCR] = {0, 0};
  int overflows = 0;

  /* The step in hand: an event (or a flush of one camera) whose expired pixels are being taken.
   * It starts as a step that expires nothing and accumulates nothing, so the first iteration
   * takes the first event: one place reads the pipe. */
  int4 ev = (int4)(0, 0, 0, 0);
  int cam = CAMERA_LEFT;
  int threshold = 0;
  bool accumulate = false;
  int flushing = 0; /* 1: left camera, 2: right camera */
  /* An expired pixel held back until the next one shows whether it ends the batch. */
  bool held = false;
  int4 held_pixel = (int4)(0, 0, 0, 0);
  bool running = true;

  while (running) {
    const int at = cam * AGG_QUEUE_DEPTH + head[cam];
    const int2 oldest = ring[at];
    if (count[cam] > 0 && oldest.y < threshold) {
      /* The oldest entry expires; its pixel leaves unless a newer event refreshed it. */
      head[cam] = head[cam] == AGG_QUEUE_DEPTH - 1 ? 0 : head[cam] + 1;
      count[cam]--;
      const int p = cam * FRAME_PIXELS + oldest.x;
      if (rtime[p] == oldest.y) {
        const int x = oldest.x % IMG_W, y = oldest.x / IMG_W;
        if (held) write_channel_intel(expired, held_pixel);
        held_pixel = (int4)(rtime[p], PACK_XY(x, y), acc[p], cam);
        held = true;
        rtime[p] = EMPTY_TIME;
        acc[p] = 0;
      }
    } else {
      /* The batch is complete: the step's event accumulates, and the next step begins, in the
       * same iteration (one iteration per event besides one per entry that expires). */
      if (held) {
        held_pixel.w |= FLAG_LAST;
        write_channel_intel(expired, held_pixel);
        held = false;
      }
      if (accumulate) {
        const int x = UNPACK_X(ev.y), y = UNPACK_Y(ev.y);
        const int p = cam * FRAME_PIXELS + y * IMG_W + x;
        acc[p] += UNPACK_P(ev.z);
        rtime[p] = ev.x;
        if (count[cam] == AGG_QUEUE_DEPTH) {
          overflows++;
        } else {
          int tail = head[cam] + count[cam];
          if (tail >= AGG_QUEUE_DEPTH) tail -= AGG_QUEUE_DEPTH;
          ring[cam * AGG_QUEUE_DEPTH + tail] = (int2)(y * IMG_W + x, ev.x);
          count[cam]++;
        }
      }
      if (flushing == 0) {
        read_pipe(events_in, &ev);
        if (ev.x == END_MARK) {
          flushing = 1;
          cam = CAMERA_LEFT;
          threshold = EMPTY_TIME;
          accumulate = false;
        } else {
          cam = UNPACK_CAM(ev.z);
          /* The camera entered its next epoch: its stored times move back by one. */
          if (ev.x < previous_t[cam] - DEVICE_EPOCH_US / 2) {
            for (int i = 0; i < FRAME_PIXELS; i++)
              if (rtime[cam * FRAME_PIXELS + i] != EMPTY_TIME)
                rtime[cam * FRAME_PIXELS + i] -= DEVICE_EPOCH_US;
            for (int i = 0; i < AGG_QUEUE_DEPTH; i++)
              ring[cam * AGG_QUEUE_DEPTH + i].y -= DEVICE_EPOCH_US;
          }
          previous_t[cam] = ev.x;
          threshold = ev.x - deadline_us;
          accumulate = true;
        }
      } else if (flushing == 1) {
        flushing = 2;
        cam = CAMERA_RIGHT;
      } else {
        running = false;
      }
    }
  }
  write_channel_intel(expired, (int4)(END_MARK, overflows, 0, 0));
}

__attribute__((max_global_work_dim(0)))
__kernel void order_batches(void) {
  /* The batch: its pixels' bits per row word, the words in use per row, the rows in use. */
  uint bits[IMG_H * ROW_WORDS];
  uint row_words[IMG_H];
  int2 batch[FRAME_PIXELS]; /* (t, acc) of each pixel of the batch being collected */
  uint row_mask[ROW_MASK_WORDS];
  for (int i = 0; i < ROW_MASK_WORDS; i++) row_mask[i] = 0;

  int remaining = 0; /* pixels collected and not yet emitted */
  bool emitting = false;
  int cam = CAMERA_LEFT;
  int row = 0, word = 0;
  uint words_left = 0, bits_left = 0; /* of the current row, of the current word */
  bool running = true;

  while (running) {
    if (!emitting) {
      const int4 v = read_channel_intel(expired);
      if (v.x == END_MARK) {
        write_channel_intel(ordered, v);
        running = false;
      } else if (remaining == 0 && (v.w & FLAG_LAST)) {
        write_channel_intel(ordered, v); /* a batch of one pixel */
      } else {
        const int x = UNPACK_X(v.y), y = UNPACK_Y(v.y);
        batch[y * IMG_W + x] = (int2)(v.x, v.z);
        /* Words of rows this batch has not touched are left over from earlier batches: they read
         * as zero here, so emitting never has to clear them (no store on the emitting path). */
        const uint row_bit = 1u << (y % 32);
        const uint words = (row_mask[y / 32] & row_bit) ? row_words[y] : 0u;
        const uint word_bit = 1u << (x / 32);
        const uint old_bits = (words & word_bit) ? bits[y * ROW_WORDS + x / 32] : 0u;
        bits[y * ROW_WORDS + x / 32] = old_bits | (1u << (x % 32));
        row_words[y] = words | word_bit;
        row_mask[y / 32] |= row_bit;
        cam = v.w & 1;
        remaining++;
        emitting = (v.w & FLAG_LAST) != 0;
      }
    } else {
      if (bits_left == 0) {
        if (words_left == 0) {
          int first = 0;
#pragma unroll
          for (int i = ROW_MASK_WORDS - 1; i >= 0; i--)
            if (row_mask[i] != 0) first = i;
          const int bit = lowest_bit(row_mask[first]);
          row_mask[first] &= ~(1u << bit);
          row = first * 32 + bit;
          words_left = row_words[row];
        }
        word = lowest_bit(words_left);
        words_left &= words_left - 1;
        bits_left = bits[row * ROW_WORDS + word];
      }
      const int x = word * 32 + lowest_bit(bits_left);
      bits_left &= bits_left - 1;
      const int2 pixel = batch[row * IMG_W + x];
      remaining--;
      write_channel_intel(ordered, (int4)(pixel.x, PACK_XY(x, row), pixel.y,
                                          cam | (remaining == 0 ? FLAG_LAST : 0)));
      emitting = remaining > 0;
    }
  }
}

__attribute__((max_global_work_dim(0)))
__kernel void match(__write_only pipe int4 __attribute__((intel_host_accessible)) disparities_out) {
  int left[PADDED_H * LEFT_PADDED_W];
  int right[PADDED_H * RIGHT_PADDED_W];
  for (int i = 0; i < PADDED_H * LEFT_PADDED_W; i++) left[i] = 0;
  for (int i = 0; i < PADDED_H * RIGHT_PADDED_W; i++) right[i] = 0;

  int levels_left = 0, levels_right = 0; /* level events, for the host's accounting */
  bool running = true;
  while (running) {
    const int4 a = read_channel_intel(ordered);
    if (a.x == END_MARK) {
      int4 end = (int4)(END_MARK, a.y, levels_left, levels_right);
      write_pipe(disparities_out, &end);
      running = false;
    } else {
      const int x = UNPACK_X(a.y), y = UNPACK_Y(a.y);
      if ((a.w & 1) == CAMERA_RIGHT) {
        levels_right++;
        right[(y + BLOCK_RADIUS) * RIGHT_PADDED_W + x + PAD_LEFT_X] += a.z;
      } else {
        levels_left++;
        const int centre = (y + BLOCK_RADIUS) * LEFT_PADDED_W + x + BLOCK_RADIUS;
        left[centre] += a.z;
        int window[WINDOW][WINDOW];
#pragma unroll
        for (int dy = 0; dy < WINDOW; dy++)
#pragma unroll
          for (int dx = 0; dx < WINDOW; dx++)
            window[dy][dx] = left[(y + dy) * LEFT_PADDED_W + x + dx];
        uint best_sad = 0xFFFFFFFFu;
        int best = 0;
        for (int d0 = 0; d0 < NUM_DISPARITIES; d0 += SAD_PARALLEL) {
          /* The right frame's strip these candidates need, read once: x - B - d for d in
           * d0 .. d0 + P - 1 and dx in 0 .. 2B, leftmost column first. */
          int strip[WINDOW][WINDOW + SAD_PARALLEL - 1];
          const int first_column = x + PAD_LEFT_X - BLOCK_RADIUS - (d0 + SAD_PARALLEL - 1);
#pragma unroll
          for (int dy = 0; dy < WINDOW; dy++)
#pragma unroll
            for (int c = 0; c < WINDOW + SAD_PARALLEL - 1; c++)
              strip[dy][c] = right[(y + dy) * RIGHT_PADDED_W + first_column + c];
          uint sad[SAD_PARALLEL];
#pragma unroll
          for (int k = 0; k < SAD_PARALLEL; k++) {
            uint sum = 0;
#pragma unroll
            for (int dy = 0; dy < WINDOW; dy++)
#pragma unroll
              for (int dx = 0; dx < WINDOW; dx++)
                sum += abs(window[dy][dx] - strip[dy][dx + SAD_PARALLEL - 1 - k]);
            sad[k] = sum;
          }
          /* The smallest d of minimal SAD: a strict comparison, candidates in ascending order. */
#pragma unroll
          for (int k = 0; k < SAD_PARALLEL; k++)
            if (sad[k] < best_sad) {
              best_sad = sad[k];
              best = d0 + k;
            }
        }
        int4 out = (int4)(a.x, a.y, best, (int)best_sad);
        write_pipe(disparities_out, &out);
      }
    }
  }
}
