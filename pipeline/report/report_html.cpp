#include "pipeline/report/report_html.hpp"

#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "pipeline/case/schema.hpp"

namespace hsgsim::pipeline::html {

std::string escape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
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

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string o;
  o.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8) | static_cast<unsigned char>(in[i + 2]);
    o += t[(v >> 18) & 63];
    o += t[(v >> 12) & 63];
    o += t[(v >> 6) & 63];
    o += t[v & 63];
  }
  if (i + 1 == in.size()) {
    const unsigned v = static_cast<unsigned char>(in[i]) << 16;
    o += t[(v >> 18) & 63];
    o += t[(v >> 12) & 63];
    o += "==";
  } else if (i + 2 == in.size()) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8);
    o += t[(v >> 18) & 63];
    o += t[(v >> 12) & 63];
    o += t[(v >> 6) & 63];
    o += '=';
  }
  return o;
}

std::string image(const std::string& path, const std::string& alt) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return fmt::format("<p class=\"note\">({} was not drawn: matplotlib is missing or HSGSIM_PLOTS=off)</p>\n", escape(alt));
  std::ostringstream os;
  os << f.rdbuf();
  return fmt::format("<img alt=\"{}\" src=\"data:image/png;base64,{}\">\n", escape(alt), base64(os.str()));
}

std::string csv_table(const std::string& csv, std::size_t max_rows) {
  std::vector<std::string> lines;
  std::istringstream is(csv);
  for (std::string l; std::getline(is, l);)
    if (!l.empty()) lines.push_back(l);
  if (lines.empty()) return "";
  auto cells = [](const std::string& l) {
    std::vector<std::string> v;
    std::string cur;
    bool quoted = false;
    for (char c : l) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) { v.push_back(cur); cur.clear(); }
      else cur += c;
    }
    v.push_back(cur);
    return v;
  };
  std::string o = "<table>\n<tr>";
  for (const auto& h : cells(lines[0])) o += "<th>" + escape(h) + "</th>";
  o += "</tr>\n";
  const std::size_t n = lines.size() - 1;
  std::vector<std::size_t> keep;
  if (n <= max_rows) {
    for (std::size_t i = 1; i <= n; ++i) keep.push_back(i);
  } else {
    for (std::size_t j = 0; j < max_rows; ++j) keep.push_back(1 + j * (n - 1) / (max_rows - 1));
  }
  for (std::size_t i : keep) {
    o += "<tr>";
    for (const auto& v : cells(lines[i])) o += "<td>" + escape(v) + "</td>";
    o += "</tr>\n";
  }
  o += "</table>\n";
  if (n > max_rows) o += fmt::format("<p class=\"note\">{} of {} rows shown, evenly spaced; the file has them all.</p>\n", keep.size(), n);
  return o;
}

std::string settings_table(const Case& c) {
  std::string o = "<table>\n<tr><th>key</th><th>value</th><th></th><th>unit</th></tr>\n";
  for (const auto& k : schema()) {
    if (k.type == KeyType::table || k.type == KeyType::table_array) continue;
    const auto dot = k.path.rfind('.');
    if (dot != std::string::npos) {
      const KeySpec* parent = find_key(k.path.substr(0, dot));
      if (parent && parent->type == KeyType::table_array) continue;
    }
    const bool given = c.has(k.path);
    const std::string v = given ? show_full(*c.root().at_path(k.path).node()) : (k.default_text.empty() ? "(none)" : k.default_text);
    o += fmt::format("<tr{}><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td></tr>\n", given ? " class=\"given\"" : "", escape(k.path), escape(v),
                     given ? "case" : "default", escape(k.unit));
  }
  return o + "</table>\n";
}

std::string parts_table(const std::vector<std::pair<std::string, double>>& parts) {
  double total = 0.0;
  for (const auto& p : parts) total += p.second;
  std::string o = "<table>\n<tr><th>part</th><th>wall time [s]</th><th>share</th></tr>\n";
  for (const auto& [n, s] : parts)
    o += fmt::format("<tr><td>{}</td><td>{:.2f}</td><td>{:.1f} %</td></tr>\n", escape(n), s, total > 0 ? 100.0 * s / total : 0.0);
  return o + fmt::format("<tr><td><b>total</b></td><td><b>{:.2f}</b></td><td></td></tr>\n</table>\n", total);
}

std::string page(const std::string& title, const std::string& body) {
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{0}</title>\n<style>\n"
      "body {{ font-family: sans-serif; max-width: 72em; margin: 2em auto; padding: 0 1em; color: #222; }}\n"
      "table {{ border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 0.85em; }}\n"
      "th, td {{ border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: left; }}\n"
      "th {{ background: #eee; }} tr.given td {{ font-weight: bold; }}\n"
      "img {{ max-width: 100%; }} .note {{ color: #666; font-size: 0.9em; }} pre {{ background: #f6f6f6; padding: 0.5em; overflow-x: auto; }}\n"
      "</style>\n</head>\n<body>\n<h1>{0}</h1>\n{1}</body>\n</html>\n",
      escape(title), body);
}

}  // namespace hsgsim::pipeline::html
