/* Sizes, defaults and the event layouts of the stereo pipeline: the one copy, included by the
 * kernels (OpenCL C), the host, the model and the testbench (C++). Every value can be overridden
 * with a compile-time define (-D NAME=VALUE) for the kernels and with an option for the host. */
#ifndef THREEFOLD_STEREO_CONFIG_H
#define THREEFOLD_STEREO_CONFIG_H

/* Sensor size of the seed's simulator (DESIGN 2.4). */
#ifndef IMG_W
#define IMG_W 320
#endif
#ifndef IMG_H
#define IMG_H 240
#endif
/* A pixel expires when its newest event is older than t - DEADLINE_US (eq. 2). */
#ifndef DEADLINE_US
#define DEADLINE_US 2000
#endif
/* SAD window radius B (window 2B+1 square) and number of disparity candidates D (eq. 4). */
#ifndef BLOCK_RADIUS
#define BLOCK_RADIUS 2
#endif
#ifndef NUM_DISPARITIES
#define NUM_DISPARITIES 32
#endif
/* Both cameras' pixel memories live in one aggregator kernel (the paper's NUM_SCR). */
#define NUM_SCR 2
#define CAMERA_LEFT 0
#define CAMERA_RIGHT 1

/* Event layouts in device buffers. simple/hostpipes: 4 ints (t, x, y, p); combined/channels:
 * 3 ints (t, x | y << 16, p | camera << 8 with p stored as p + 1 in 0..2). */
#define EVENT_STRIDE 4
#define PACKED_EVENT_STRIDE 3
#define PACK_XY(x, y) ((x) | ((y) << 16))
#define UNPACK_X(xy) ((xy) & 0xFFFF)
#define UNPACK_Y(xy) (((xy) >> 16) & 0xFFFF)
#define PACK_PC(p, cam) (((p) + 1) | ((cam) << 8))
#define UNPACK_P(pc) (((pc) & 0xFF) - 1)
#define UNPACK_CAM(pc) (((pc) >> 8) & 0xFF)
/* Aggregated and level events in output buffers and channels: 4 ints (t, x | y << 16, value,
 * camera); `simple` writes the paper's (t, x, y, acc). */
#define AGG_STRIDE 4
/* The terminator of output buffers and of channel streams. */
#define END_MARK (-1)
/* The time of an EMPTY pixel (the seed's INT_MAX): never older than any threshold. */
#define EMPTY_TIME 0x7FFFFFFF
/* Device times run in epochs of DEVICE_EPOCH_US (2^30 - 1 us, 17.9 minutes): the host sends
 * t mod DEVICE_EPOCH_US + DEVICE_EPOCH_US, so a camera's times stay in [E, 2E), below EMPTY_TIME,
 * and go down only when the camera enters its next epoch (deadline_scan.h). A recording of any
 * length fits; the seed kept plain times and refused one past 2^31 us. */
#define DEVICE_EPOCH_US 0x3FFFFFFF

/* The deadline scan's inner (x) loop unroll factor: the paper spends its area here. */
#ifndef SCAN_UNROLL
#define SCAN_UNROLL IMG_W
#endif
/* Depth of the hostpipes design's host pipes (set by the host and BSP on a real board). */
#ifndef HOST_PIPE_DEPTH
#define HOST_PIPE_DEPTH 64
#endif
/* Declared depth of the channels design's ca2p channel (aggregator -> pixel producer). */
#ifndef CA2P_DEPTH
#define CA2P_DEPTH 16
#endif

#endif
