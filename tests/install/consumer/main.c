/* The installed C API from C: writes one event and verifies the log. */
#include <stdio.h>

#include "cramq/log/cramq_log.h"

int main(int argc, char** argv) {
  cramq_log_writer* w = NULL;
  cramq_log_verify_result r;
  if (argc != 2 || cramq_log_writer_open(argv[1], NULL, 0, 1, &w) != CRAMQ_LOG_OK) return 2;
  cramq_log_event(w, cramq_log_atom(w, "PickUp"), 5);
  cramq_log_writer_free(w);
  if (cramq_log_verify(argv[1], &r) != CRAMQ_LOG_OK) return 3;
  printf("consumer_c: %llu events, integrity %d\n", (unsigned long long)r.events, r.integrity);
  return r.events == 1 && r.integrity == 0 ? 0 : 1;
}
