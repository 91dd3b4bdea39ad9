#pragma once
// The report pages' HTML: one stylesheet, the page's start and end, and a small builder that
// escapes every text it is given (markup made here, an SVG figure or a tag, goes in as raw()).

#include "catchsim/viz/figure.hpp"

#include <cstdio>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>

namespace catchsim::html {

/// A number as printf's format `f` shows it ("%.2f %%").
inline std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

class Builder {
 public:
  Builder& raw(std::string_view markup) {
    out_ += markup;
    return *this;
  }
  Builder& text(std::string_view s) {
    out_ += xml_escape(std::string(s));
    return *this;
  }
  /// <tag a="v" ...>, each value escaped; a void element (img) has no close().
  Builder& open(std::string_view tag, std::initializer_list<std::pair<std::string_view, std::string>> attributes = {}) {
    raw("<").raw(tag);
    for (const auto& [name, value] : attributes) raw(" ").raw(name).raw("=\"").text(value).raw("\"");
    return raw(">");
  }
  Builder& close(std::string_view tag) { return raw("</").raw(tag).raw(">"); }
  /// <a href="href">text</a>.
  Builder& link(const std::string& href, std::string_view s) { return open("a", {{"href", href}}).text(s).close("a"); }
  /// <tag>text</tag>, the text escaped.
  Builder& element(std::string_view tag, std::string_view s) {
    return raw("<").raw(tag).raw(">").text(s).raw("</").raw(tag).raw(">");
  }
  /// A table row of cells, each escaped; `header` for <th>.
  template <class Cells>
  Builder& row(const Cells& cells, bool header = false) {
    raw("<tr>");
    for (const auto& c : cells) element(header ? "th" : "td", c);
    return raw("</tr>\n");
  }
  const std::string& str() const { return out_; }

 private:
  std::string out_;
};

/// <!DOCTYPE html> to <body>, with the one stylesheet of every report page.
std::string page_start(const std::string& title);
/// The end of a report page: a script that lets a headless browser check it, and the closing tags.
/// Once loaded, the title counts the pictures that rendered (decoded images, laid-out inline SVG
/// figures), and the body's data-figures lists each figure's box on the page (x,y,w,h;...) with
/// data-height the page's height, so that a screenshot can be checked figure by figure.
std::string page_end();

}  // namespace catchsim::html
