#include "bench/runner/svg_plot.h"

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace ncsfm {
namespace bench {
namespace {

// A strict little XML checker: element nesting, quoted attributes, escaped text. Counts elements by name and
// collects the text content of <text> elements.
struct XmlSummary {
  bool ok = false;
  std::string error;
  std::map<std::string, int> counts;
  std::vector<std::string> texts;
  std::string root;
};

bool CheckEntities(const std::string& s) {
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '<' || s[i] == '>') return false;
    if (s[i] != '&') continue;
    const size_t semi = s.find(';', i);
    if (semi == std::string::npos) return false;
    const std::string entity = s.substr(i, semi - i + 1);
    if (entity != "&amp;" && entity != "&lt;" && entity != "&gt;" && entity != "&quot;" && entity != "&apos;") {
      return false;
    }
  }
  return true;
}

XmlSummary ParseXml(const std::string& xml) {
  XmlSummary summary;
  std::vector<std::string> stack;
  size_t i = 0;
  if (xml.compare(0, 5, "<?xml") == 0) i = xml.find("?>") + 2;
  while (i < xml.size()) {
    const size_t lt = xml.find('<', i);
    const std::string text = xml.substr(i, lt == std::string::npos ? std::string::npos : lt - i);
    if (!CheckEntities(text)) {
      summary.error = "bad text: " + text;
      return summary;
    }
    if (!stack.empty() && stack.back() == "text" && text.find_first_not_of(" \n") != std::string::npos) {
      summary.texts.push_back(text);
    }
    if (lt == std::string::npos) break;
    const size_t gt = xml.find('>', lt);
    if (gt == std::string::npos) {
      summary.error = "unterminated tag";
      return summary;
    }
    std::string tag = xml.substr(lt + 1, gt - lt - 1);
    i = gt + 1;
    if (!tag.empty() && tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (stack.empty() || stack.back() != name) {
        summary.error = "mismatched </" + name + ">";
        return summary;
      }
      stack.pop_back();
      continue;
    }
    const bool self_closing = !tag.empty() && tag.back() == '/';
    if (self_closing) tag.pop_back();
    const size_t name_end = tag.find_first_of(" \n");
    const std::string name = tag.substr(0, name_end);
    if (name.empty()) {
      summary.error = "empty tag";
      return summary;
    }
    // Attributes: name="value" pairs separated by blanks.
    size_t k = name_end;
    while (k != std::string::npos && k < tag.size()) {
      k = tag.find_first_not_of(" \n", k);
      if (k == std::string::npos) break;
      const size_t eq = tag.find('=', k);
      if (eq == std::string::npos || eq + 1 >= tag.size() || tag[eq + 1] != '"') {
        summary.error = "bad attribute in <" + name + ">";
        return summary;
      }
      const size_t close = tag.find('"', eq + 2);
      if (close == std::string::npos || !CheckEntities(tag.substr(eq + 2, close - eq - 2))) {
        summary.error = "bad attribute value in <" + name + ">";
        return summary;
      }
      k = close + 1;
    }
    if (stack.empty()) {
      if (!summary.root.empty()) {
        summary.error = "two root elements";
        return summary;
      }
      summary.root = name;
    }
    ++summary.counts[name];
    if (!self_closing) stack.push_back(name);
  }
  if (!stack.empty()) {
    summary.error = "unclosed <" + stack.back() + ">";
    return summary;
  }
  summary.ok = true;
  return summary;
}

bool Contains(const std::vector<std::string>& texts, const std::string& s) {
  for (const std::string& t : texts) {
    if (t == s) return true;
  }
  return false;
}

PlotSpec TwoSeriesPlot() {
  PlotSpec spec;
  spec.title = "rig: error <vs> noise & more";
  spec.x_label = "noise (px)";
  spec.y_label = "error (deg)";
  spec.log_y = true;
  spec.series.push_back({"opengv_17pt", {0, 0.5, 1, 2}, {1e-12, 0.05, 0.1, 0.2}});
  // A failure (inf) in the middle breaks the line into two runs.
  spec.series.push_back({"a\"b'c", {0, 0.5, 1, 2}, {1e-3, std::numeric_limits<double>::infinity(), 0.02, 0.04}});
  return spec;
}

TEST(SvgPlot, IsWellFormedWithTheExpectedElements) {
  const std::string svg = RenderSvg(TwoSeriesPlot());
  const XmlSummary xml = ParseXml(svg);
  ASSERT_TRUE(xml.ok) << xml.error << "\n" << svg;
  EXPECT_EQ(xml.root, "svg");
  EXPECT_NE(svg.find("xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  // Series 1: one run of 4 points; series 2: runs of 1 and 2 points (a single point draws no line).
  EXPECT_EQ(xml.counts.at("polyline"), 2);
  EXPECT_EQ(xml.counts.at("circle"), 4 + 3);
  // Title, axis labels and legend entries are present and escaped.
  EXPECT_TRUE(Contains(xml.texts, "rig: error &lt;vs&gt; noise &amp; more"));
  EXPECT_TRUE(Contains(xml.texts, "noise (px)"));
  EXPECT_TRUE(Contains(xml.texts, "error (deg)"));
  EXPECT_TRUE(Contains(xml.texts, "opengv_17pt"));
  EXPECT_TRUE(Contains(xml.texts, "a&quot;b&apos;c"));
  EXPECT_FALSE(Contains(xml.texts, "no data"));
}

TEST(SvgPlot, LogAxisHasDecadeTicks) {
  const XmlSummary xml = ParseXml(RenderSvg(TwoSeriesPlot()));
  ASSERT_TRUE(xml.ok) << xml.error;
  // y spans 1e-12 .. 0.2: decades 1e-12 .. 1 (one tick label every 2 decades beyond 8 decades).
  EXPECT_TRUE(Contains(xml.texts, "1e-12"));
  EXPECT_TRUE(Contains(xml.texts, "1"));
  // Linear x axis from 0 to 2 with 1-2-5 steps.
  EXPECT_TRUE(Contains(xml.texts, "0"));
  EXPECT_TRUE(Contains(xml.texts, "2"));
}

TEST(SvgPlot, NonPositiveValuesAreDroppedOnLogAxes) {
  PlotSpec spec;
  spec.log_x = true;
  spec.log_y = true;
  spec.series.push_back({"m", {10, 100, 1000}, {0.0, 5.0, 50.0}});
  const XmlSummary xml = ParseXml(RenderSvg(spec));
  ASSERT_TRUE(xml.ok) << xml.error;
  EXPECT_EQ(xml.counts.at("circle"), 2);
  EXPECT_EQ(xml.counts.at("polyline"), 1);
  EXPECT_TRUE(Contains(xml.texts, "100"));
}

TEST(SvgPlot, EmptyPlotSaysNoData) {
  PlotSpec spec;
  spec.title = "empty";
  spec.series.push_back({"m", {1.0}, {std::numeric_limits<double>::quiet_NaN()}});
  const XmlSummary xml = ParseXml(RenderSvg(spec));
  ASSERT_TRUE(xml.ok) << xml.error;
  EXPECT_EQ(xml.counts.count("circle"), 0u);
  EXPECT_TRUE(Contains(xml.texts, "no data"));
  EXPECT_TRUE(Contains(xml.texts, "m"));
}

TEST(SvgPlot, XmlEscape) { EXPECT_EQ(XmlEscape("<a & 'b'>\""), "&lt;a &amp; &apos;b&apos;&gt;&quot;"); }

}  // namespace
}  // namespace bench
}  // namespace ncsfm
