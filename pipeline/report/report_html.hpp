#pragma once
//! \file pipeline/report/report_html.hpp
//! Pieces of a self-contained HTML report (DIR/report.html): images embedded as base64 data
//! URIs, CSV files as tables, every case key with the value it ran with. No scripts, no
//! external resources: the file opens offline in any browser.

#include <string>
#include <utility>
#include <vector>

#include "pipeline/case/case.hpp"

namespace hsgsim::pipeline::html {

[[nodiscard]] std::string escape(const std::string& s);
[[nodiscard]] std::string base64(const std::string& bytes);
//! <img> with the PNG at `path` embedded; a note when the file is absent (no matplotlib).
[[nodiscard]] std::string image(const std::string& path, const std::string& alt);
//! A CSV text as a table (the header row as <th>); more than max_rows rows: evenly thinned,
//! the first and last kept, and a note saying so.
[[nodiscard]] std::string csv_table(const std::string& csv, std::size_t max_rows = 60);
//! Every key of the schema (pipeline/case/schema.hpp) that is not a table, with the value the
//! case gives (marked) or its default; children of [[arrays of tables]] are shown by the
//! caller.
[[nodiscard]] std::string settings_table(const Case& c);
//! name, seconds rows as a table with each part's share.
[[nodiscard]] std::string parts_table(const std::vector<std::pair<std::string, double>>& parts);
//! The page: a title and the body's sections (already HTML).
[[nodiscard]] std::string page(const std::string& title, const std::string& body);

}  // namespace hsgsim::pipeline::html
