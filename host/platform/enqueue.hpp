#pragma once
// How every clEnqueueXxx puts its command on the device: the checks of the queue and wait list
// every one of them makes, the command's event, a blocking call's wait.
#include "platform/cl_objects.hpp"

namespace threefold::platform {

// Checks `queue` and the wait list (CL_INVALID_COMMAND_QUEUE, CL_INVALID_EVENT_WAIT_LIST,
// CL_INVALID_CONTEXT); CL_SUCCESS when the command may be enqueued.
cl_int check_enqueue(cl_command_queue queue, cl_uint num_waits, const cl_event* waits);

// Gives the command its event (and *event_out one too), submits it, and with `blocking` runs
// the device until it has ended. check_enqueue must have passed.
cl_int enqueue(cl_command_queue queue, cl_command_type type, Command command, cl_uint num_waits,
               const cl_event* waits, cl_event* event_out, bool blocking);

// Runs the device until every command of `queue` has ended (clFinish).
void wait_for_queue(cl_command_queue queue);
// Runs the device until `event` has completed; with `must` false it may stop short when only a
// user event nobody has set could let it go on.
bool wait_for_event(cl_event event, bool must = true);

}  // namespace threefold::platform
