#pragma once
// Gives the pages of freed heap memory back to the system (bounded memory, issue 18). A stage
// that frees many small blocks (the survey's beams, the prepared clouds' kd-trees, hash-map
// nodes) leaves them resident otherwise, and the next stage's large arrays come on top.
// glibc only (malloc_trim); elsewhere it does nothing. Never changes an answer.
namespace slam {

void return_free_memory();

}  // namespace slam
