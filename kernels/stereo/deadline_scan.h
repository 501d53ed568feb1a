/* The part of the per-event deadline scan every design shares: a whole row of one camera's
 * pixel times against the threshold at once, the unrolled comparators the paper spends its area
 * on. The emission that follows differs per design (buffer, channel, host pipe). */
#ifndef THREEFOLD_DEADLINE_SCAN_H
#define THREEFOLD_DEADLINE_SCAN_H

int rowHasExpired(STATE_PTR int* rtime, int row_start, int thr) {
  int row_expired = 0;
  UNROLL(SCAN_UNROLL)
  for (int x = 0; x < IMG_W; x++) row_expired |= rtime[row_start + x] < thr;
  return row_expired;
}

#endif
