#pragma once
// The task drawn for a terminal: the grid with state ids, starts and terminals, then the
// rewards, rules and labels, so `rarl task show` answers "what does this task say?" at a glance.
#include <string>

#include "task/task.hpp"

namespace rarl::cli {

std::string draw_task(const Task& task, bool color);

// Word-wraps a paragraph to `width` columns.
std::string wrap(const std::string& text, size_t width);

}  // namespace rarl::cli
