#include "apps/sweep/report.h"
#include "kernels/json_text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <unordered_map>
#include <optional>
#include <tuple>

#include "apps/sweep/spec.h"

namespace plensim::sweep {

namespace {

std::string esc(const std::string& s) {
    std::string o;
    for (char c : s) {
        switch (c) {
            case '&': o += "&amp;"; break;
            case '<': o += "&lt;"; break;
            case '>': o += "&gt;"; break;
            case '"': o += "&quot;"; break;
            default: o += c;
        }
    }
    return o;
}

std::optional<double> number(const Row& r, const std::string& key) {
    auto it = r.find(key);
    if (it == r.end() || !it->is_number()) return std::nullopt;
    return it->get<double>();
}

std::string status(const Row& r) { return r.value("status", std::string()); }

std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
    return b;
}

std::vector<double> nice_ticks(double lo, double hi, int target = 5) {
    if (!(hi > lo)) return {lo};
    const double raw = (hi - lo) / target;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    double step = mag;
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (raw <= m * mag) {
            step = m * mag;
            break;
        }
    std::vector<double> t;
    for (double v = std::ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) t.push_back(std::abs(v) < step * 1e-9 ? 0 : v);
    return t;
}

constexpr int kW = 640, kH = 420, kL = 70, kR = 20, kT = 40, kB = 60;

struct Frame {
    double x0, x1, y0, y1;
    double sx(double x) const { return kL + (x - x0) / (x1 - x0) * (kW - kL - kR); }
    double sy(double y) const { return kH - kB - (y - y0) / (y1 - y0) * (kH - kT - kB); }
};

void pad(double& lo, double& hi) {
    if (!(hi > lo)) {
        const double d = lo == 0 ? 1 : std::abs(lo) * 0.1;
        lo -= d;
        hi += d;
    } else {
        const double d = (hi - lo) * 0.06;
        lo -= d;
        hi += d;
    }
}

std::string svg_open(const std::string& title) {
    return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(kW) + "\" height=\"" +
           std::to_string(kH) + "\" viewBox=\"0 0 " + std::to_string(kW) + " " + std::to_string(kH) +
           "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
           "<text x=\"" + std::to_string(kW / 2) + "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" + esc(title) +
           "</text>\n";
}

std::string y_axis(const Frame& f, const std::string& label) {
    std::string s;
    for (double t : nice_ticks(f.y0, f.y1)) {
        const double y = f.sy(t);
        s += "<line x1=\"" + fmt(kL) + "\" x2=\"" + fmt(kW - kR) + "\" y1=\"" + fmt(y) + "\" y2=\"" + fmt(y) +
             "\" stroke=\"#e4e4e4\"/><text x=\"" + fmt(kL - 6) + "\" y=\"" + fmt(y + 4) +
             "\" text-anchor=\"end\">" + fmt(t) + "</text>\n";
    }
    s += "<line x1=\"" + fmt(kL) + "\" x2=\"" + fmt(kL) + "\" y1=\"" + fmt(kT) + "\" y2=\"" + fmt(kH - kB) +
         "\" stroke=\"black\"/>\n";
    s += "<text transform=\"translate(16," + fmt((kT + kH - kB) / 2.0) + ") rotate(-90)\" text-anchor=\"middle\">" +
         esc(label) + "</text>\n";
    return s;
}

std::string x_axis_line(const std::string& label) {
    return "<line x1=\"" + fmt(kL) + "\" x2=\"" + fmt(kW - kR) + "\" y1=\"" + fmt(kH - kB) + "\" y2=\"" +
           fmt(kH - kB) + "\" stroke=\"black\"/>\n<text x=\"" + fmt((kL + kW - kR) / 2.0) + "\" y=\"" + fmt(kH - 14) +
           "\" text-anchor=\"middle\">" + esc(label) + "</text>\n";
}

std::string no_data(const std::string& title) {
    return svg_open(title) + "<text x=\"" + std::to_string(kW / 2) + "\" y=\"" + std::to_string(kH / 2) +
           "\" text-anchor=\"middle\" fill=\"#888\">no points with execution_time_ms yet</text>\n</svg>\n";
}

std::string point_label(const Row& r) {
    std::string s = r.value("point_id", std::string()) + " [" + status(r) + "]";
    if (auto t = number(r, "execution_time_ms")) s += " time " + fmt(*t) + " ms";
    if (auto b = number(r, "bram18k")) s += ", BRAM_18K " + fmt(*b);
    return s;
}

}  // namespace

std::vector<std::size_t> pareto_front(const std::vector<Row>& rows) {
    std::vector<std::size_t> cand;
    for (std::size_t i = 0; i < rows.size(); ++i)
        if (status(rows[i]) == "ok" && number(rows[i], "execution_time_ms") && number(rows[i], "bram18k"))
            cand.push_back(i);
    std::sort(cand.begin(), cand.end(), [&](std::size_t a, std::size_t b) {
        const double ba = *number(rows[a], "bram18k"), bb = *number(rows[b], "bram18k");
        if (ba != bb) return ba < bb;
        return *number(rows[a], "execution_time_ms") < *number(rows[b], "execution_time_ms");
    });
    std::vector<std::size_t> front;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i : cand) {
        const double t = *number(rows[i], "execution_time_ms");
        if (t < best) {
            front.push_back(i);
            best = t;
        }
    }
    return front;
}

std::optional<std::size_t> fastest_ok_point(const std::vector<Row>& rows) {
    std::optional<std::size_t> best;
    auto key = [&](std::size_t i) {
        // a point without a BRAM figure loses a tie in time: it is not known to be the smaller
        return std::tuple(*number(rows[i], "execution_time_ms"), number(rows[i], "bram18k").value_or(std::numeric_limits<double>::infinity()),
                          rows[i].value("point_index", std::int64_t{0}));
    };
    for (std::size_t i = 0; i < rows.size(); ++i)
        if (status(rows[i]) == "ok" && number(rows[i], "execution_time_ms") && (!best || key(i) < key(*best))) best = i;
    return best;
}

std::string fastest_summary(const std::vector<AxisInfo>& axes, const std::vector<Row>& rows) {
    const std::optional<std::size_t> best = fastest_ok_point(rows);
    if (!best) return "no point ran within the constraints";
    const Row& r = rows[*best];
    std::string assignments;
    for (const AxisInfo& a : axes) {
        const auto it = r.find(a.key);
        if (it == r.end()) continue;
        assignments += (assignments.empty() ? "" : ", ") + a.key + "=" + (it->is_string() ? it->get<std::string>() : json_text(*it));
    }
    char figures[96];
    std::snprintf(figures, sizeof figures, "%.3f ms", *number(r, "execution_time_ms"));
    std::string s = "fastest within the constraints: point " + std::to_string(r.value("point_index", std::int64_t{0})) + " (" +
                    assignments + "): " + figures;
    if (auto b = number(r, "bram18k")) s += ", " + std::to_string(std::llround(*b)) + " BRAM_18K";
    return s;
}

std::string pareto_svg(const std::vector<Row>& rows) {
    const std::string title = "Execution time vs BRAM_18K (Pareto front: minimise both)";
    std::vector<std::size_t> plotted;
    for (std::size_t i = 0; i < rows.size(); ++i)
        if (number(rows[i], "execution_time_ms") && number(rows[i], "bram18k")) plotted.push_back(i);
    if (plotted.empty()) return no_data(title);
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (std::size_t i : plotted) {
        x0 = std::min(x0, *number(rows[i], "bram18k"));
        x1 = std::max(x1, *number(rows[i], "bram18k"));
        y0 = std::min(y0, *number(rows[i], "execution_time_ms"));
        y1 = std::max(y1, *number(rows[i], "execution_time_ms"));
    }
    pad(x0, x1);
    pad(y0, y1);
    const Frame f{x0, x1, y0, y1};
    std::string s = svg_open(title) + y_axis(f, "execution_time_ms");
    for (double t : nice_ticks(x0, x1))
        s += "<line x1=\"" + fmt(f.sx(t)) + "\" x2=\"" + fmt(f.sx(t)) + "\" y1=\"" + fmt(kH - kB) + "\" y2=\"" +
             fmt(kH - kB + 5) + "\" stroke=\"black\"/><text x=\"" + fmt(f.sx(t)) + "\" y=\"" + fmt(kH - kB + 18) +
             "\" text-anchor=\"middle\">" + fmt(t) + "</text>\n";
    s += x_axis_line("bram18k (BRAM_18K)");
    const std::vector<std::size_t> front = pareto_front(rows);
    if (!front.empty()) {
        std::string path;
        for (std::size_t k = 0; k < front.size(); ++k) {
            const double x = f.sx(*number(rows[front[k]], "bram18k")), y = f.sy(*number(rows[front[k]], "execution_time_ms"));
            if (k == 0) path += "M" + fmt(x) + "," + fmt(y);
            else path += " H" + fmt(x) + " V" + fmt(y);
        }
        s += "<path d=\"" + path + "\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"1.5\" stroke-dasharray=\"4 3\"/>\n";
    }
    std::vector<bool> on_front_of(rows.size(), false);
    for (std::size_t i : front) on_front_of[i] = true;
    for (std::size_t i : plotted) {
        const bool on_front = on_front_of[i];
        const std::string st = status(rows[i]);
        const std::string fill = on_front ? "#d62728" : st == "ok" ? "#1f77b4" : "#bbbbbb";
        s += "<circle class=\"pt\" cx=\"" + fmt(f.sx(*number(rows[i], "bram18k"))) + "\" cy=\"" +
             fmt(f.sy(*number(rows[i], "execution_time_ms"))) + "\" r=\"" + (on_front ? "5.5" : "4") + "\" fill=\"" +
             fill + "\" stroke=\"black\" stroke-width=\"0.5\"><title>" + esc(point_label(rows[i])) +
             (on_front ? " (Pareto)" : "") + "</title></circle>\n";
    }
    const int lx = kW - kR - 150;
    s += "<g font-size=\"11\"><circle cx=\"" + fmt(lx) + "\" cy=\"" + fmt(kT + 6) + "\" r=\"5\" fill=\"#d62728\"/><text x=\"" +
         fmt(lx + 10) + "\" y=\"" + fmt(kT + 10) + "\">Pareto front</text><circle cx=\"" + fmt(lx) + "\" cy=\"" +
         fmt(kT + 22) + "\" r=\"4\" fill=\"#1f77b4\"/><text x=\"" + fmt(lx + 10) + "\" y=\"" + fmt(kT + 26) +
         "\">ok</text><circle cx=\"" + fmt(lx) + "\" cy=\"" + fmt(kT + 38) + "\" r=\"4\" fill=\"#bbbbbb\"/><text x=\"" +
         fmt(lx + 10) + "\" y=\"" + fmt(kT + 42) + "\">rejected by a constraint</text></g>\n";
    return s + "</svg>\n";
}

namespace {

// A tick label that fits `slot_px` at the 12 px sans-serif of the plots (about 7 px a character):
// a path keeps its file name, anything still too long its end after an ellipsis.
std::string tick_label(const std::string& value, double slot_px) {
    const auto max_chars = static_cast<std::size_t>(std::max(4.0, slot_px / 7.0));
    if (value.size() <= max_chars) return value;
    std::string shown = value;
    if (const std::size_t slash = shown.find_last_of('/'); slash != std::string::npos) shown = shown.substr(slash + 1);
    if (shown.size() <= max_chars) return shown;
    return "\u2026" + shown.substr(shown.size() - (max_chars - 1));
}

}  // namespace

std::string axis_svg(const AxisInfo& axis, const std::vector<Row>& rows) {
    const std::string title = "Mean execution time per value of " + axis.key;
    std::vector<std::pair<std::size_t, double>> means;  // value index -> mean
    // One pass over the rows, each to its value's sum: a sweep has up to 10^6 values an axis and
    // 10^7 rows, so a pass per value would not end.
    // A value a zipped axis lists again has one mean, drawn at each of its positions.
    std::unordered_map<std::string, std::size_t> distinct_of;
    distinct_of.reserve(axis.values.size());
    std::vector<std::size_t> distinct(axis.values.size());
    for (std::size_t v = 0; v < axis.values.size(); ++v) distinct[v] = distinct_of.emplace(axis.values[v], distinct_of.size()).first->second;
    std::vector<double> sums(distinct_of.size(), 0.0);
    std::vector<std::size_t> distinct_counts(distinct_of.size(), 0);
    for (const Row& r : rows) {
        const auto t = number(r, "execution_time_ms");
        if (!t || (status(r) != "ok" && status(r) != "rejected")) continue;
        const auto it = distinct_of.find(csv_cell(r, axis.key));
        if (it == distinct_of.end()) continue;
        sums[it->second] += *t;
        ++distinct_counts[it->second];
    }
    std::vector<std::size_t> counts(axis.values.size(), 0);
    for (std::size_t v = 0; v < axis.values.size(); ++v) {
        counts[v] = distinct_counts[distinct[v]];
        if (counts[v]) means.emplace_back(v, sums[distinct[v]] / static_cast<double>(counts[v]));
    }
    if (means.empty()) return no_data(title);
    double y0 = 0, y1 = -1e300;
    for (auto& [v, m] : means) y1 = std::max(y1, m);
    y1 *= 1.1;
    if (!(y1 > 0)) y1 = 1;
    const Frame f{-0.5, static_cast<double>(axis.values.size()) - 0.5, y0, y1};
    std::string s = svg_open(title) + y_axis(f, "mean execution_time_ms");
    const double bw = std::min(60.0, (kW - kL - kR) / static_cast<double>(axis.values.size()) * 0.6);
    const double slot_px = (kW - kL - kR) / static_cast<double>(axis.values.size());
    for (std::size_t v = 0; v < axis.values.size(); ++v) {
        const double x = f.sx(static_cast<double>(v));
        s += "<text x=\"" + fmt(x) + "\" y=\"" + fmt(kH - kB + 18) + "\" text-anchor=\"middle\"><title>" + esc(axis.values[v]) +
             "</title>" + esc(tick_label(axis.values[v], slot_px)) + "</text>\n";
    }
    for (auto& [v, m] : means) {
        const double x = f.sx(static_cast<double>(v));
        s += "<rect x=\"" + fmt(x - bw / 2) + "\" y=\"" + fmt(f.sy(m)) + "\" width=\"" + fmt(bw) + "\" height=\"" +
             fmt(f.sy(0) - f.sy(m)) + "\" fill=\"#1f77b4\" opacity=\"0.8\"><title>" + esc(axis.key + " = " + axis.values[v]) +
             ": mean " + fmt(m) + " ms over " + std::to_string(counts[v]) + " points</title></rect>\n<text x=\"" +
             fmt(x) + "\" y=\"" + fmt(f.sy(m) - 4) + "\" text-anchor=\"middle\" font-size=\"10\">" + fmt(m) + "</text>\n";
    }
    s += x_axis_line(axis.key);
    return s + "</svg>\n";
}

std::string report_html(const std::string& title, const std::vector<std::string>& columns,
                        const std::vector<AxisInfo>& axes, const std::vector<Row>& rows) {
    std::map<std::string, int> by_status;
    for (const Row& r : rows) ++by_status[status(r)];
    const std::vector<std::size_t> front = pareto_front(rows);
    std::string h =
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + esc(title) +
        "</title>\n<style>body{font-family:sans-serif;margin:20px;color:#222}table{border-collapse:collapse;font-size:12px}"
        "th,td{border:1px solid #ccc;padding:3px 6px;text-align:right;white-space:nowrap}th{background:#f0f0f0;cursor:pointer;"
        "position:sticky;top:0}th.asc:after{content:' \\25B2'}th.desc:after{content:' \\25BC'}tr.failed td,tr.timeout td{background:#fde0e0}"
        "tr.rejected td{color:#888}tr.pareto td{background:#e6f4e6;font-weight:bold}.plots svg{margin:6px;border:1px solid #ddd}"
        "td.err{text-align:left;white-space:normal;max-width:40em}</style></head><body>\n<h1>" + esc(title) + "</h1>\n<p>" +
        std::to_string(rows.size()) + " points:";
    for (const auto& [st, n] : by_status) {
        h += ' ';
        h += std::to_string(n);
        h += ' ';
        h += esc(st);
        h += ';';
    }
    h += ' ';
    h += std::to_string(front.size()) + " on the Pareto front (highlighted).</p>\n<p><b>" + esc(fastest_summary(axes, rows)) +
         "</b></p>\n<div class=\"plots\">\n" +
         pareto_svg(rows);
    for (const AxisInfo& a : axes) h += axis_svg(a, rows);
    h += "</div>\n<h2>All points</h2><p>Click a column header to sort.</p>\n<table id=\"t\"><thead><tr>";
    for (const std::string& c : columns) h += "<th>" + esc(c) + "</th>";
    h += "</tr></thead><tbody>\n";
    std::vector<bool> on_front_of(rows.size(), false);
    for (std::size_t i : front) on_front_of[i] = true;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const bool on_front = on_front_of[i];
        h += "<tr class=\"" + esc(status(rows[i])) + (on_front ? " pareto" : "") + "\">";
        for (const std::string& c : columns)
            h += std::string(c == "error" ? "<td class=\"err\">" : "<td>") + esc(csv_cell(rows[i], c)) + "</td>";
        h += "</tr>\n";
    }
    h += "</tbody></table>\n<script>\n"
         "(function(){var t=document.getElementById('t');var ths=t.tHead.rows[0].cells;\n"
         "for(var i=0;i<ths.length;i++)(function(i){ths[i].onclick=function(){\n"
         " var asc=!this.classList.contains('asc');for(var k=0;k<ths.length;k++)ths[k].className='';\n"
         " this.className=asc?'asc':'desc';var b=t.tBodies[0];var rs=Array.prototype.slice.call(b.rows);\n"
         " rs.sort(function(x,y){var a=x.cells[i].textContent,c=y.cells[i].textContent;var na=parseFloat(a),nc=parseFloat(c);\n"
         "  var r=(!isNaN(na)&&!isNaN(nc)&&isFinite(a)&&isFinite(c))?na-nc:(a<c?-1:a>c?1:0);return asc?r:-r;});\n"
         " rs.forEach(function(r){b.appendChild(r);});};})(i);})();\n</script>\n</body></html>\n";
    return h;
}

std::vector<std::pair<std::string, std::string>> report_files(const std::string& dir, const std::string& title,
                                                              const std::vector<std::string>& columns, const std::vector<AxisInfo>& axes,
                                                              const std::vector<Row>& rows) {
    const std::filesystem::path d(dir);
    std::vector<std::pair<std::string, std::string>> files{{(d / "report.html").string(), report_html(title, columns, axes, rows)},
                                                           {(d / "pareto.svg").string(), pareto_svg(rows)}};
    for (const AxisInfo& a : axes) files.emplace_back((d / ("axis_" + a.key + ".svg")).string(), axis_svg(a, rows));
    return files;
}

void write_report(const std::string& dir, const std::string& title, const std::vector<std::string>& columns,
                  const std::vector<AxisInfo>& axes, const std::vector<Row>& rows) {
    for (const auto& [path, text] : report_files(dir, title, columns, axes, rows)) write_file_durable(path, text);
}

}  // namespace plensim::sweep
