// An Intel OpenCL channel as RTL: a FIFO of DEPTH words of WIDTH bits with valid/ready on both
// sides. A write is taken (in_valid && in_ready) while the FIFO is not full, a read
// (out_valid && out_ready) while it holds a word; a word written at a clock edge is at the output
// from that edge on, so it can be read one cycle after it was written, as in the cycle model's
// channels (model/cycle/cycle_sim.hpp). A full FIFO refuses a write even in a cycle that reads.
module channel_fifo #(
    parameter int WIDTH = 128,
    parameter int DEPTH = 16
) (
    input logic clk,
    input logic reset,
    input logic in_valid,
    output logic in_ready,
    input logic [WIDTH-1:0] in_data,
    output logic out_valid,
    input logic out_ready,
    output logic [WIDTH-1:0] out_data,
    output logic [$clog2(DEPTH+1)-1:0] fill
);
  localparam int AW = DEPTH > 1 ? $clog2(DEPTH) : 1;
  localparam int CW = $clog2(DEPTH + 1);

  logic [WIDTH-1:0] words[DEPTH];
  logic [AW-1:0] read_at, write_at;
  logic [CW-1:0] count;

  wire push = in_valid && in_ready;
  wire pop = out_valid && out_ready;

  assign in_ready = count != CW'(DEPTH);
  assign out_valid = count != '0;
  assign out_data = words[read_at];
  assign fill = count;

  wire [AW-1:0] read_next = read_at == AW'(DEPTH - 1) ? '0 : read_at + AW'(1);
  wire [AW-1:0] write_next = write_at == AW'(DEPTH - 1) ? '0 : write_at + AW'(1);

  always_ff @(posedge clk) begin
    if (reset) begin
      read_at <= '0;
      write_at <= '0;
      count <= '0;
    end else begin
      if (push) begin
        words[write_at] <= in_data;
        write_at <= write_next;
      end
      if (pop) read_at <= read_next;
      if (push && !pop) count <= count + CW'(1);
      else if (pop && !push) count <= count - CW'(1);
    end
  end
endmodule
