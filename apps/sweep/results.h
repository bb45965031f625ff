#pragma once
// Crash-safe result files of a sweep: DIR/results.jsonl (authoritative) and DIR/results.csv.
// Every row is appended with one write() of the complete line followed by fsync(), JSONL first,
// so an interrupted sweep leaves only complete rows; open() truncates a torn last line and
// rebuilds the CSV from the JSONL when they disagree. finalize() rewrites both sorted by
// point_index (temp file + fsync + rename, atomic).
#include <array>
#include <set>
#include <string_view>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace plensim::sweep {

// The statuses a sweep records for a point (results.jsonl `status`, apps/sweep_command.cpp): ran
// and met the constraints, ran and broke one, failed to run, killed at its timeout.
inline constexpr std::array<std::string_view, 4> kPointStatuses{"ok", "rejected", "failed", "timeout"};

using Row = nlohmann::ordered_json;

// Text of one CSV line (RFC 4180 quoting), no newline.
std::string csv_line(const std::vector<std::string>& cells);
// Cells of one CSV line (inverse of csv_line).
std::vector<std::string> parse_csv_line(const std::string& line);
// A row's cell for a column: "" when absent or null, strings as they are, numbers as JSON.
std::string csv_cell(const Row& row, const std::string& column);

// Truncates `path` after its last '\n' when it ends in a partial line; returns the bytes cut.
std::size_t truncate_torn_tail(const std::string& path);
// Rows of a JSONL file; a trailing partial line is ignored (read-only; its length goes to
// `torn_tail_bytes`). InputError naming the file and line for a complete line that is not a row:
// a JSON object with a string point_id, an integer point_index >= 0 and, if any, a string status.
std::vector<Row> read_jsonl(const std::string& path, std::size_t* torn_tail_bytes = nullptr);
// The rows of DIR/results.jsonl (torn tail ignored, its length to `torn_tail_bytes`), judged
// against DIR/results.csv as ResultsStore judges a directory it resumes: InputError naming the
// point when the CSV holds a row that ran (ok or rejected) which the JSONL lacks, since merging
// from the JSONL would lose it. Read-only; what merge reads its inputs and --out with.
std::vector<Row> read_rows_judged(const std::string& dir, std::size_t* torn_tail_bytes = nullptr);
// Writes `text` to `path` atomically (temp file, fsync, rename, fsync of the directory).
void write_file_durable(const std::string& path, const std::string& text);
// Sorted by point_index, one row per point_id: the first, unless a later one ran (ok or rejected)
// where the first did not (failed, timeout). `differing` counts duplicates whose status differs.
std::vector<Row> dedupe_sorted(std::vector<Row> rows, std::size_t* differing = nullptr);

class ResultsStore {
public:
    // Opens (creating) DIR/results.jsonl and DIR/results.csv for appending. First judges them,
    // touching nothing when it refuses (InputError: the CSV header is not `columns`, a different
    // sweep wrote it; or the CSV holds a row that ran which the JSONL lacks, torn or not); then
    // truncates torn last lines (reported in `notes`) and rebuilds a CSV that disagrees.
    ResultsStore(const std::string& dir, std::vector<std::string> columns);
    ~ResultsStore();
    ResultsStore(const ResultsStore&) = delete;
    ResultsStore& operator=(const ResultsStore&) = delete;

    const std::vector<Row>& rows() const { return rows_; }
    bool done(const std::string& point_id) const { return done_.count(point_id) != 0; }
    const std::vector<std::string>& notes() const { return notes_; }

    void append(const Row& row);
    // Rewrites both files sorted by point_index.
    void finalize();

private:
    void write_line(int fd, const std::string& path, const std::string& line);
    void rewrite_csv();

    std::string dir_, jsonl_path_, csv_path_;
    std::vector<std::string> columns_;
    std::vector<Row> rows_;
    std::set<std::string> done_;
    std::vector<std::string> notes_;
    int jsonl_fd_ = -1;
    int csv_fd_ = -1;
};

std::string csv_text(const std::vector<std::string>& columns, const std::vector<Row>& rows);
std::string jsonl_text(const std::vector<Row>& rows);

}  // namespace plensim::sweep
