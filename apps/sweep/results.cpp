#include "apps/sweep/results.h"
#include "kernels/json_text.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "kernels/errors.h"

namespace plensim::sweep {

namespace fs = std::filesystem;

namespace {

std::string read_all(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

[[noreturn]] void io_fail(const std::string& path, const std::string& what) {
    throw InputError(located(path, 0, what + ": " + std::strerror(errno)));
}

void write_fully(int fd, const std::string& path, const std::string& text) {
    // One write() call for the line; loop only if the kernel wrote part of it (not on regular
    // files in practice).
    std::size_t off = 0;
    while (off < text.size()) {
        const ssize_t n = ::write(fd, text.data() + off, text.size() - off);
        if (n < 0) {
            if (errno == EINTR) continue;
            io_fail(path, "cannot write");
        }
        off += static_cast<std::size_t>(n);
    }
}

void fsync_dir(const std::string& dir) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
        (void)::fsync(fd);
        ::close(fd);
    }
}

}  // namespace

std::string csv_line(const std::vector<std::string>& cells) {
    std::string out;
    for (std::size_t i = 0; i < cells.size(); ++i) {
        if (i) out += ',';
        const std::string& c = cells[i];
        if (c.find_first_of(",\"\n\r") == std::string::npos) {
            out += c;
        } else {
            out += '"';
            for (char ch : c) {
                if (ch == '"') out += '"';
                out += ch == '\n' || ch == '\r' ? ' ' : ch;
            }
            out += '"';
        }
    }
    return out;
}

std::vector<std::string> parse_csv_line(const std::string& line) {
    std::vector<std::string> cells(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char ch = line[i];
        if (quoted) {
            if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') cells.back() += '"', ++i;
            else if (ch == '"') quoted = false;
            else cells.back() += ch;
        } else if (ch == '"') {
            quoted = true;
        } else if (ch == ',') {
            cells.emplace_back();
        } else {
            cells.back() += ch;
        }
    }
    return cells;
}

std::string csv_cell(const Row& row, const std::string& column) {
    auto it = row.find(column);
    if (it == row.end() || it->is_null()) return "";
    if (it->is_string()) return it->get<std::string>();
    return json_text(*it);
}

std::string csv_text(const std::vector<std::string>& columns, const std::vector<Row>& rows) {
    std::string text = csv_line(columns) + "\n";
    for (const Row& r : rows) {
        std::vector<std::string> cells;
        for (const std::string& c : columns) cells.push_back(csv_cell(r, c));
        text += csv_line(cells) + "\n";
    }
    return text;
}

std::string jsonl_text(const std::vector<Row>& rows) {
    std::string text;
    for (const Row& r : rows) text += json_text(r) + "\n";
    return text;
}

std::size_t truncate_torn_tail(const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) return 0;
    const std::string text = read_all(path);
    if (text.empty() || text.back() == '\n') return 0;
    const std::size_t keep = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
    const int fd = ::open(path.c_str(), O_WRONLY);
    if (fd < 0) io_fail(path, "cannot open");
    if (::ftruncate(fd, static_cast<off_t>(keep)) != 0) {
        ::close(fd);
        io_fail(path, "cannot truncate");
    }
    (void)::fsync(fd);
    ::close(fd);
    return text.size() - keep;
}

// What is wrong with a parsed line as a result row; empty when it is one.
std::string row_defect(const Row& r) {
    if (r.is_discarded() || !r.is_object()) return "not a JSON object";
    if (!r.contains("point_id") || !r["point_id"].is_string()) return "point_id is not a string";
    if (!r.contains("point_index") || !r["point_index"].is_number_unsigned()) return "point_index is not an integer >= 0";
    if (r.contains("status") && !r["status"].is_string()) return "status is not a string";
    // Another word would be taken as done on resume and carried into the results unjudged.
    if (r.contains("status")) {
        const std::string status = r["status"].get<std::string>();
        if (std::find(kPointStatuses.begin(), kPointStatuses.end(), status) == kPointStatuses.end()) {
            return "status '" + status + "' is none of " + joined(kPointStatuses);
        }
    }
    return {};
}

std::vector<Row> read_jsonl(const std::string& path, std::size_t* torn_tail_bytes) {
    std::vector<Row> rows;
    if (torn_tail_bytes) *torn_tail_bytes = 0;
    std::error_code ec;
    if (!fs::exists(path, ec)) return rows;
    // A directory reads as no text, which would pass for a sweep that has run no point yet.
    if (!fs::is_regular_file(path, ec)) throw InputError(located(path, 0, "not a regular file"));
    const std::string text = read_all(path);
    std::size_t pos = 0;
    int line_no = 0;
    while (pos < text.size()) {
        const std::size_t nl = text.find('\n', pos);
        if (nl == std::string::npos) {   // torn tail: not a row
            if (torn_tail_bytes) *torn_tail_bytes = text.size() - pos;
            break;
        }
        ++line_no;
        const std::string line = text.substr(pos, nl - pos);
        pos = nl + 1;
        if (line.empty()) continue;
        Row r = Row::parse(line, nullptr, false);
        if (const std::string defect = row_defect(r); !defect.empty())
            throw InputError(located(path, line_no, "not a result row (" + defect + ")"));
        rows.push_back(std::move(r));
    }
    return rows;
}

void write_file_durable(const std::string& path, const std::string& text) {
    const std::string tmp = path + ".tmp";
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) io_fail(tmp, "cannot create");
    // A failed write leaves no temp file behind, and `path` as it was.
    const auto fail = [&](const std::string& file, const std::string& what) {
        const int error = errno;
        ::close(fd);
        ::unlink(tmp.c_str());
        errno = error;
        io_fail(file, what);
    };
    try {
        write_fully(fd, tmp, text);
    } catch (const InputError&) {
        ::close(fd);
        ::unlink(tmp.c_str());
        throw;
    }
    if (::fsync(fd) != 0) fail(tmp, "cannot fsync");
    if (::rename(tmp.c_str(), path.c_str()) != 0) fail(path, "cannot rename " + tmp + " to it");
    ::close(fd);
    fsync_dir(fs::path(path).parent_path().string().empty() ? "." : fs::path(path).parent_path().string());
}

namespace {
// A point that ran (its row judged ok or rejected) has a result; failed and timed-out rows do not.
bool ran_status(const std::string& status) { return status == "ok" || status == "rejected"; }
bool ran(const Row& r) { return ran_status(r.value("status", std::string())); }
}  // namespace

std::vector<Row> dedupe_sorted(std::vector<Row> rows, std::size_t* differing) {
    if (differing) *differing = 0;
    std::vector<Row> out;
    std::map<std::string, std::size_t> at;   // point_id -> index in out
    for (Row& r : rows) {
        const auto [it, fresh] = at.emplace(r.value("point_id", std::string()), out.size());
        if (fresh) {
            out.push_back(std::move(r));
            continue;
        }
        Row& kept = out[it->second];
        if (differing && kept.value("status", std::string()) != r.value("status", std::string())) ++*differing;
        if (!ran(kept) && ran(r)) kept = std::move(r);   // a result beats a failure
    }
    std::stable_sort(out.begin(), out.end(), [](const Row& a, const Row& b) {
        return a.value("point_index", std::size_t{0}) < b.value("point_index", std::size_t{0});
    });
    return out;
}

namespace {

// A row of the CSV that ran (ok or rejected) but has none in the JSONL: the JSONL, written first,
// lost it (removed or cut), and rebuilding the CSV from it, or merging from it, would lose it too.
// A failed row may be missing: deleting it from results.jsonl is how its point is retried.
// `csv`: results.csv's text, header first, without a torn last line; `rows_of`: the point_ids of
// results.jsonl. Returns the first such point_id, or ""; counts the CSV's rows into *csv_rows.
std::string ran_point_missing(const std::string& csv, const std::vector<std::string>& columns, const std::set<std::string>& rows_of,
                              std::size_t* csv_rows = nullptr) {
    std::istringstream in(csv);
    std::string first, line;
    std::getline(in, first);
    const auto column = [&](const char* name) {
        return static_cast<std::size_t>(std::find(columns.begin(), columns.end(), name) - columns.begin());
    };
    const std::size_t id_column = column("point_id"), status_column = column("status");
    std::string lost_point;
    std::size_t count = 0;
    while (std::getline(in, line)) {
        ++count;
        const std::vector<std::string> cells = parse_csv_line(line);
        const bool ran_point = status_column < cells.size() && ran_status(cells[status_column]);
        if (lost_point.empty() && ran_point && id_column < cells.size() && !rows_of.count(cells[id_column])) lost_point = cells[id_column];
    }
    if (csv_rows) *csv_rows = count;
    return lost_point;
}

// The bytes after a text's last newline: a line a crash cut short, no row.
std::size_t torn_tail_of(const std::string& text) {
    return text.empty() || text.back() == '\n' ? 0 : text.size() - (text.rfind('\n') + 1);
}

// The refusal of a directory whose results.jsonl lacks a row its results.csv holds as run.
InputError lost_row_error(const std::string& jsonl_path, const std::string& point, std::size_t jsonl_torn, const std::string& torn_note,
                          const std::string& remedy) {
    return InputError(located(jsonl_path, 0, "has no row of point " + point + ", which results.csv holds as run" +
                                                 (jsonl_torn ? " (its last line is torn, " + std::to_string(jsonl_torn) + " bytes" + torn_note + ")"
                                                             : std::string()) +
                                                 ": " + remedy));
}

}  // namespace

std::vector<Row> read_rows_judged(const std::string& dir, std::size_t* torn_tail_bytes) {
    const std::string jsonl = (fs::path(dir) / "results.jsonl").string(), csv_path = (fs::path(dir) / "results.csv").string();
    // The CSV first: a sweep still running writes a row's JSONL line before its CSV line, so a CSV
    // read before the JSONL holds no row the JSONL does not.
    std::error_code ec;
    std::string csv = fs::is_regular_file(csv_path, ec) ? read_all(csv_path) : std::string();
    csv.resize(csv.size() - torn_tail_of(csv));
    std::size_t torn = 0;
    std::vector<Row> rows = read_jsonl(jsonl, &torn);
    if (torn_tail_bytes) *torn_tail_bytes = torn;
    if (csv.empty()) return rows;
    std::set<std::string> ids;
    for (const Row& r : rows) ids.insert(r["point_id"].get<std::string>());
    if (const std::string lost = ran_point_missing(csv, parse_csv_line(csv.substr(0, csv.find('\n'))), ids); !lost.empty())
        throw lost_row_error(jsonl, lost, torn, "", "the directory's record of its points is incomplete; restore results.jsonl before merging");
    return rows;
}

ResultsStore::ResultsStore(const std::string& dir, std::vector<std::string> columns)
    : dir_(dir),
      jsonl_path_((fs::path(dir) / "results.jsonl").string()),
      csv_path_((fs::path(dir) / "results.csv").string()),
      columns_(std::move(columns)) {
    // The directory is judged before a torn line is cut or the CSV rebuilt, so one that is refused
    // is left as it was.
    std::size_t jsonl_torn = 0;
    rows_ = read_jsonl(jsonl_path_, &jsonl_torn);
    for (const Row& r : rows_) done_.insert(r.value("point_id", std::string()));

    // The CSV must carry this sweep's header and the same rows as the JSONL (it is written
    // second, so a crash between the two writes leaves it one row short). Its torn last line is no row.
    const std::string header = csv_line(columns_);
    std::error_code ec;
    std::string csv = fs::exists(csv_path_, ec) ? read_all(csv_path_) : std::string();
    // With no results.jsonl beside it no sweep wrote rows here: a results.csv that does not begin
    // with this sweep's header (a file of the user's, with or without a last newline) is not cut or
    // rewritten as a torn record would be.
    if (!csv.empty() && !fs::is_regular_file(jsonl_path_, ec) && csv.rfind(header + "\n", 0) != 0)
        throw InputError(located(csv_path_, 1, "written by a different sweep (header differs); use another --out"));
    const std::size_t csv_torn = torn_tail_of(csv);
    csv.resize(csv.size() - csv_torn);
    bool csv_exists = !csv.empty();
    // A header of another sweep over no rows at all (a sweep interrupted before its first point
    // ended, which leaves its empty results.jsonl beside it) holds nothing to keep: this sweep
    // writes its own. (Without a results.jsonl it was refused above.)
    if (csv_exists && rows_.empty() && csv.find('\n') + 1 == csv.size() && csv.substr(0, csv.size() - 1) != header) {
        notes_.push_back(csv_path_ + ": held another sweep's header and no rows; rewritten");
        csv_exists = false;
    }
    std::size_t csv_rows = 0;
    std::string lost_point;
    if (csv_exists) {
        if (csv.substr(0, csv.find('\n')) != header)
            throw InputError(located(csv_path_, 1, "written by a different sweep (header differs); use another --out"));
        lost_point = ran_point_missing(csv, columns_, done_, &csv_rows);
    }
    // A crash tears the JSONL's last row before its CSV row is written; a torn row the CSV holds
    // whole was cut afterwards (by hand, a damaged disk), and cutting it off would lose it.
    if (!lost_point.empty())
        throw lost_row_error(jsonl_path_, lost_point, jsonl_torn, "; left as it is",
                             "the sweep's record of its points is incomplete; restore results.jsonl or use another --out");
    for (const auto& [path, torn] : {std::pair{&jsonl_path_, jsonl_torn}, std::pair{&csv_path_, csv_torn}})
        if (torn && truncate_torn_tail(*path))
            notes_.push_back(*path + ": truncated a torn last line (" + std::to_string(torn) + " bytes)");
    if (!csv_exists || csv_rows != rows_.size()) {
        if (csv_exists) notes_.push_back(csv_path_ + ": rebuilt from results.jsonl");
        rewrite_csv();
    }
    jsonl_fd_ = ::open(jsonl_path_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (jsonl_fd_ < 0) io_fail(jsonl_path_, "cannot open");
    csv_fd_ = ::open(csv_path_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (csv_fd_ < 0) io_fail(csv_path_, "cannot open");
    fsync_dir(dir_);
}

ResultsStore::~ResultsStore() {
    if (jsonl_fd_ >= 0) ::close(jsonl_fd_);
    if (csv_fd_ >= 0) ::close(csv_fd_);
}

void ResultsStore::rewrite_csv() { write_file_durable(csv_path_, csv_text(columns_, rows_)); }

void ResultsStore::write_line(int fd, const std::string& path, const std::string& line) {
    write_fully(fd, path, line);
    if (::fsync(fd) != 0) io_fail(path, "cannot fsync");
}

void ResultsStore::append(const Row& row) {
    write_line(jsonl_fd_, jsonl_path_, json_text(row) + "\n");
    std::vector<std::string> cells;
    for (const std::string& c : columns_) cells.push_back(csv_cell(row, c));
    write_line(csv_fd_, csv_path_, csv_line(cells) + "\n");
    rows_.push_back(row);
    done_.insert(row.value("point_id", std::string()));
}

void ResultsStore::finalize() {
    rows_ = dedupe_sorted(rows_);
    write_file_durable(jsonl_path_, jsonl_text(rows_));
    rewrite_csv();
    // Reopen the append descriptors on the new files.
    ::close(jsonl_fd_);
    ::close(csv_fd_);
    jsonl_fd_ = ::open(jsonl_path_.c_str(), O_WRONLY | O_APPEND);
    csv_fd_ = ::open(csv_path_.c_str(), O_WRONLY | O_APPEND);
}

}  // namespace plensim::sweep
