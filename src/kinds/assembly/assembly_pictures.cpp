#include "kinds/assembly/assembly_pictures.hpp"

#include <graphviz/gvc.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "report/canvas.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;

constexpr double kLeft = 70, kRight = 30, kTop = 44, kLane = 56, kGap = 18;

Rgb lighter(Rgb c, double f) {
  auto mix = [f](unsigned char v) { return static_cast<unsigned char>(v + (255 - v) * f); };
  return {mix(c.r), mix(c.g), mix(c.b)};
}

void box(cairo_t* cr, double x, double y, double w, double h, Rgb fill, double alpha = 1.0) {
  set(cr, fill, alpha);
  cairo_rectangle(cr, x, y, w, h);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x + 0.5, y + 0.5, std::max(0.0, w - 1), h - 1);
  cairo_stroke(cr);
}

void hatch(cairo_t* cr, double x, double y, double w, double h) {
  cairo_save(cr);
  cairo_rectangle(cr, x, y, w, h);
  cairo_clip(cr);
  cairo_set_source_rgba(cr, 0.35, 0.2, 0.0, 0.6);
  cairo_set_line_width(cr, 1.5);
  for (double s = x - h; s < x + w; s += 7) {
    cairo_move_to(cr, s, y + h);
    cairo_line_to(cr, s + h, y);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

void vertical(cairo_t* cr, double x, double y0, double y1, Rgb c, double dash, const std::string& label, double label_y) {
  set(cr, c);
  cairo_set_line_width(cr, 2);
  if (dash > 0) {
    const double pattern[] = {dash, dash * 0.7};
    cairo_set_dash(cr, pattern, 2, 0);
  }
  cairo_move_to(cr, x, y0);
  cairo_line_to(cr, x, y1);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  text(cr, x + 4, label_y, label, 11);
}

}  // namespace

void draw_gantt(const AssemblyTask& task, const Schedule& s, const GanttMarks& marks, const fs::path& path) {
  int horizon = std::max(1, s.end_time);
  if (marks.robust) horizon = std::max(horizon, *marks.robust);
  if (marks.nominal) horizon = std::max(horizon, *marks.nominal);
  const double scale = std::clamp(1100.0 / horizon, 1.0, 60.0);
  const int width = static_cast<int>(kLeft + kRight + horizon * scale + 60);
  const double lanes_bottom = kTop + 2 * kLane + kGap;
  const int height = static_cast<int>(lanes_bottom + 110);
  Canvas canvas(path, std::max(width, 620), height);
  cairo_t* cr = canvas.cr();
  set(cr, kFreeColour);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  text(cr, kLeft, 24, marks.title.empty() ? task.name : marks.title, 15);

  auto lane_y = [](Agent a) { return kTop + (a == Agent::robot ? 0 : kLane + kGap); };
  auto x_of = [scale](double t) { return kLeft + t * scale; };
  for (Agent a : kAgents) {
    set(cr, lighter(a == Agent::robot ? kRobotColour : kHumanColour, 0.93));
    cairo_rectangle(cr, kLeft, lane_y(a), horizon * scale, kLane);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, 10, lane_y(a) + kLane / 2 + 5, std::string(name_of(a)), 14);
  }
  struct Label {
    double x, y, room;
    std::string full, short_form;
  };
  std::vector<Label> labels;  // drawn after every box, so that none hides one
  // A run of one-unit holds of one part (or of delays) is one box: what the robot is doing is
  // guarding the part, and a row of tiny boxes would hide it.
  std::vector<ScheduledWork> shown;
  int last[kNumAgents] = {-1, -1};
  for (const auto& w : s.work) {
    int& l = last[index_of(w.agent)];
    if (l >= 0 && (w.work == Work::hold || w.work == Work::wait) && shown[l].work == w.work && shown[l].op == w.op &&
        shown[l].end == w.start) {
      shown[l].end = w.end;
      continue;
    }
    l = static_cast<int>(shown.size());
    shown.push_back(w);
  }
  // A hold's or delay's label sits above its thin box and may run past it, up to the agent's next
  // box (whose own label it would otherwise run into: "hold cover" into "cover").
  std::vector<double> next_start(shown.size(), horizon);
  {
    double after[kNumAgents] = {static_cast<double>(horizon), static_cast<double>(horizon)};
    for (size_t i = shown.size(); i-- > 0;) {
      next_start[i] = after[index_of(shown[i].agent)];
      after[index_of(shown[i].agent)] = shown[i].start;
    }
  }
  for (size_t i = 0; i < shown.size(); ++i) {
    const ScheduledWork& w = shown[i];
    const double end = w.end >= 0 ? w.end : s.end_time;
    const double x = x_of(w.start), len = std::max(1.0, (end - w.start) * scale), y = lane_y(w.agent);
    const Rgb own = w.agent == Agent::robot ? kRobotColour : kHumanColour;
    const std::string id = w.op >= 0 ? task.op(w.op).id : "";
    std::string label = id;
    switch (w.work) {
      case Work::start:
        box(cr, x, y + 4, len, kLane - 8, lighter(own, 0.25));
        break;
      case Work::mistake:  // out of order: it will be defective
        box(cr, x, y + 4, len, kLane - 8, lighter(kMistakeColour, 0.35));
        cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
        cairo_set_line_width(cr, 2);
        cairo_move_to(cr, x + 2, y + 6);
        cairo_line_to(cr, x + len - 2, y + kLane - 6);
        cairo_move_to(cr, x + 2, y + kLane - 6);
        cairo_line_to(cr, x + len - 2, y + 6);
        cairo_stroke(cr);
        label = id + " (mistake)";
        break;
      case Work::rework:
        box(cr, x, y + 4, len, kLane - 8, kReworkColour);
        hatch(cr, x, y + 4, len, kLane - 8);
        label = "rework " + id;
        break;
      case Work::hold:
        box(cr, x, y + kLane * 0.55, len, kLane * 0.4, kHoldColour, 0.8);
        label = "hold " + id;
        break;
      case Work::wait:  // dawdling on the delay budget
        set(cr, kHoldColour);
        cairo_set_line_width(cr, 1.5);
        {
          const double pattern[] = {3, 3};
          cairo_set_dash(cr, pattern, 2, 0);
        }
        cairo_rectangle(cr, x + 0.5, y + kLane * 0.55, len - 1, kLane * 0.4);
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0);
        label = "delay";
        break;
      case Work::free:
        continue;
    }
    const bool small_box = w.work == Work::hold || w.work == Work::wait;
    const double room = small_box ? std::max(len, x_of(next_start[i]) - x) : len;
    labels.push_back({x, small_box ? y + kLane * 0.45 : y + kLane / 2 + 4, room, label, id});
  }
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  for (const auto& l : labels) {
    if (text_width(cr, l.full, 11) + 4 < l.room) text(cr, l.x + 3, l.y, l.full, 11);
    else if (text_width(cr, l.short_form, 9) + 2 < l.room) text(cr, l.x + 1, l.y, l.short_form, 9);
  }

  // The time axis.
  const double axis_y = lanes_bottom + 8;
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_set_line_width(cr, 1);
  cairo_move_to(cr, kLeft, axis_y);
  cairo_line_to(cr, kLeft + horizon * scale, axis_y);
  cairo_stroke(cr);
  for (double t : ticks(0, horizon, 10, 1.0)) {
    cairo_move_to(cr, x_of(t), axis_y);
    cairo_line_to(cr, x_of(t), axis_y + 4);
    cairo_stroke(cr);
    text(cr, x_of(t), axis_y + 14, fmt::format("{:g}", t), 10, true);
  }
  text(cr, kLeft + horizon * scale + 8, axis_y + 4, "t", 11);

  // The lines that say how long it took and what was guaranteed.
  const double top = kTop - 6, bottom = lanes_bottom + 2;
  if (marks.nominal) vertical(cr, x_of(*marks.nominal), top, bottom, {120, 120, 120}, 2, fmt::format("T_nom {}", *marks.nominal), top + 2);
  if (marks.robust) vertical(cr, x_of(*marks.robust), top, bottom, kRobustLineColour, 7, fmt::format("T_rob {}", *marks.robust), top - 10);
  vertical(cr, x_of(s.end_time), top, bottom, {0, 0, 0}, 0,
           s.complete ? fmt::format("makespan {}", s.end_time) : fmt::format("cut off at {}", s.end_time), bottom + 40);

  // Legend.
  double lx = kLeft;
  const double ly = height - 26;
  auto legend = [&](Rgb c, const std::string& what, bool hatched = false) {
    box(cr, lx, ly - 10, 16, 12, c);
    if (hatched) hatch(cr, lx, ly - 10, 16, 12);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, lx + 20, ly, what, 11);
    lx += 28 + text_width(cr, what, 11) + 14;
  };
  legend(lighter(kRobotColour, 0.25), "robot");
  legend(lighter(kHumanColour, 0.25), "human");
  legend(lighter(kMistakeColour, 0.35), "mistake (defective)");
  legend(kReworkColour, "rework", true);
  legend(kHoldColour, "hold / delay");
  canvas.finish();
}

// One Graphviz context for the whole process: its text layout plugin keeps a pointer to the last
// font name it measured, which a context freed between drawings would leave dangling.
GVC_t* graphviz() {
  static GVC_t* const gvc = gvContext();
  return gvc;
}

void draw_precedence_graph(const AssemblyTask& task, const fs::path& path) {
  GVC_t* gvc = graphviz();
  // cgraph takes mutable C strings; these buffers outlive every call that gets one.
  auto c = [](std::string& s) { return s.data(); };
  std::string graph_name = "precedence";
  Agraph_t* g = agopen(c(graph_name), Agdirected, nullptr);
  std::unique_ptr<Agraph_t, int (*)(Agraph_t*)> owned(g, agclose);
  std::string k_rankdir = "rankdir", v_lr = task.size() > 12 ? "LR" : "TB", empty;
  std::string k_shape = "shape", v_box = "box", k_style = "style", v_style = "rounded,filled", k_fill = "fillcolor",
              k_label = "label", k_font = "fontname", v_font = "DejaVu Sans", k_size = "fontsize", v_size = "11";
  agsafeset(g, c(k_rankdir), c(v_lr), c(empty));
  std::vector<Agnode_t*> nodes;
  for (const auto& op : task.operations) {
    std::string name = op.id;
    Agnode_t* n = agnode(g, c(name), 1);
    std::string label = op.id + "\n" + (op.can(Agent::robot) ? fmt::format("R {}", op.duration.robot) : std::string("R -")) + "  " +
                        (op.can(Agent::human) ? fmt::format("H {}", op.duration.human) : std::string("H -"));
    if (op.rework > 0) label += fmt::format("\nrework {}", op.rework);
    std::string fill = !op.can(Agent::human) ? "#f7c9c9" : !op.can(Agent::robot) ? "#c9ecce" : "#ffffff";
    agsafeset(n, c(k_shape), c(v_box), c(empty));
    agsafeset(n, c(k_style), c(v_style), c(empty));
    agsafeset(n, c(k_fill), c(fill), c(empty));
    agsafeset(n, c(k_label), c(label), c(empty));
    agsafeset(n, c(k_font), c(v_font), c(empty));
    agsafeset(n, c(k_size), c(v_size), c(empty));
    nodes.push_back(n);
  }
  for (int x = 0; x < task.size(); ++x)
    for (OpIndex p : task.op(x).after) agedge(g, nodes[p], nodes[x], nullptr, 1);
  if (gvLayout(gvc, g, "dot") != 0) throw std::runtime_error("Graphviz could not lay out the precedence graph");
  const std::string format = path.extension() == ".svg" ? "svg" : "png";
  const std::string tmp = path.string() + ".tmp";
  const int rendered = gvRenderFilename(gvc, g, format.c_str(), tmp.c_str());
  gvFreeLayout(gvc, g);
  if (rendered != 0) throw std::runtime_error("Graphviz could not render " + path.string() + " as " + format);
  fs::rename(tmp, path);
}

}  // namespace rarl
