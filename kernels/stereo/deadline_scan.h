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

/* A camera's time fell by more than half an epoch from its previous event's: it entered its next
 * epoch (a small step back is out-of-order input, not an epoch). Its stored times move back by
 * one epoch, into [0, E) (still below every threshold of the new epoch and never EMPTY_TIME), so
 * the scan keeps the seed's one comparison `rtime < thr`. Runs once per camera per 17.9 minutes.
 * The caller keeps the previous time (in a register where it can: a memory round trip per event
 * would be a loop-carried dependence as long as the event's load). */
void followEpoch(int scr, int ts, int previousTs, STATE_PTR int* rtime) {
  if (ts < previousTs - DEVICE_EPOCH_US / 2) {
    const int base = scr * IMG_W * IMG_H;
    for (int i = 0; i < IMG_W * IMG_H; i++)
      if (rtime[base + i] != EMPTY_TIME) rtime[base + i] -= DEVICE_EPOCH_US;
  }
}

#endif
