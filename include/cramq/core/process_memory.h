// Process-wide memory settings for cramq's short-lived query processes.
#pragma once

namespace cramq {

// Call first thing in main(), before any thread starts. On glibc/Linux it keeps freed heap with the
// process and backs the first 64 MB of heap growth with transparent huge pages; elsewhere it does
// nothing. Why: on the virtual machines cramq runs on, the first touch of each 4 KB page is a slow
// fault, and a query process touches thousands of them (SQLite's page cache alone), so fresh memory
// can cost more than the query. A 2 MB page is one fault.
void prepare_process_heap();

}  // namespace cramq
