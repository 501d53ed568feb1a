// The level producer of the `channels` design (kernels/stereo/channels.cl, combinedPixelProducer)
// as a pipelined block: both cameras' level frames in one block RAM, one ca2p packet in and one
// level event out per cycle.
//
// In:  (t, xy, polarity sum, camera) with xy = x | y << 16; t = -1 is the end packet.
// Out: (t, xy, level, camera), level = the pixel's level after adding the packet's sum; the end
//      packet goes through unchanged (t = -1), without touching the frames.
// clear: starts zeroing both frames, one word per cycle (NUM_SCR * IMG_W * IMG_H cycles), the
//      kernel's `initialize` loop; in_ready is low meanwhile.
//
// Timing (documented, checked by testbench/cosim): II = issue_interval (1 .. 15; 1 is this
// block's design point, a larger one mimics a kernel loop of that II), one packet accepted every
// issue_interval cycles while the output is free; a packet accepted at edge k has its level event at the output from edge k + 2
// (stage 1: frame read; stage 2: add, write back, output register). A read-during-write returns
// the old word, so a packet for the pixel written in the same edge takes the new level from a
// forwarding register instead.
module level_producer #(
    parameter int IMG_W = 320,
    parameter int IMG_H = 240,
    parameter int NUM_SCR = 2
) (
    input logic clk,
    input logic reset,
    input logic clear,
    output logic clearing,
    input logic [3:0] issue_interval,
    input logic in_valid,
    output logic in_ready,
    input logic [31:0] in_t,
    input logic [31:0] in_xy,
    input logic [31:0] in_value,
    input logic [31:0] in_camera,
    output logic out_valid,
    input logic out_ready,
    output logic [31:0] out_t,
    output logic [31:0] out_xy,
    output logic [31:0] out_level,
    output logic [31:0] out_camera
);
  localparam int FRAME = IMG_W * IMG_H;
  localparam int WORDS = NUM_SCR * FRAME;
  localparam int AW = $clog2(WORDS);

  logic [31:0] levels[WORDS];

  // The whole pipeline moves when the output register is free or being read.
  wire advance = !out_valid || out_ready;
  logic [3:0] since_take;  // cycles since the last packet was taken, saturating
  assign in_ready = advance && !clearing && ({1'b0, since_take} + 5'd1 >= {1'b0, issue_interval});
  wire take = in_valid && in_ready;

  localparam int CAMERA_BITS = NUM_SCR > 1 ? $clog2(NUM_SCR) : 1;
  wire in_end = in_t == 32'hFFFF_FFFF;
  wire [AW-1:0] in_address = AW'(in_camera[CAMERA_BITS-1:0]) * AW'(FRAME) +
                             AW'(in_xy[31:16]) * AW'(IMG_W) + AW'(in_xy[15:0]);
  // The camera number's upper bits are always zero (the kernel's layout has room for more).
  /* verilator lint_off UNUSEDSIGNAL */
  wire unused_camera_bits = &{1'b0, in_camera[31:CAMERA_BITS]};
  /* verilator lint_on UNUSEDSIGNAL */

  // Stage 1 -> 2 registers and the frame's read port.
  logic s2_valid, s2_end;
  logic [31:0] s2_t, s2_xy, s2_value, s2_camera;
  logic [AW-1:0] s2_address;
  logic [31:0] read_word;
  // The last word written, for the read-during-write of the next packet.
  logic last_valid;
  logic [AW-1:0] last_address;
  logic [31:0] last_level;
  logic [AW-1:0] clear_at;

  wire [31:0] old_level = last_valid && last_address == s2_address ? last_level : read_word;
  wire [31:0] new_level = old_level + s2_value;

  always_ff @(posedge clk) begin
    if (reset || take) since_take <= '0;
    else if (since_take != 4'hF) since_take <= since_take + 4'd1;
  end

  always_ff @(posedge clk) begin
    if (reset) begin
      s2_valid <= 1'b0;
      out_valid <= 1'b0;
      last_valid <= 1'b0;
      clearing <= 1'b0;
      clear_at <= '0;
    end else if (clearing) begin
      levels[clear_at] <= '0;
      last_valid <= 1'b0;
      clear_at <= clear_at + AW'(1);
      if (clear_at == AW'(WORDS - 1)) clearing <= 1'b0;
    end else if (clear && !s2_valid && !out_valid) begin
      clearing <= 1'b1;
      clear_at <= '0;
    end else if (advance) begin
      s2_valid <= take;
      if (take) begin
        s2_end <= in_end;
        s2_t <= in_t;
        s2_xy <= in_xy;
        s2_value <= in_value;
        s2_camera <= in_camera;
        s2_address <= in_address;
        read_word <= levels[in_address];
      end
      out_valid <= s2_valid;
      if (s2_valid) begin
        out_t <= s2_t;
        out_xy <= s2_xy;
        out_camera <= s2_camera;
        out_level <= s2_end ? 32'hFFFF_FFFF : new_level;
        if (!s2_end) begin
          levels[s2_address] <= new_level;
          last_valid <= 1'b1;
          last_address <= s2_address;
          last_level <= new_level;
        end
      end
    end
  end
endmodule
