// report.html: self-contained (nothing fetched, figures as data URIs), and it renders in a real browser —
// headless Chromium (Debian `chromium`, installed by .ci/setup) loads it with no console message, decodes
// every <img>, and renders it to a screenshot.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/csv_table.hpp"
#include "workflows/figure.hpp"
#include "workflows/html_report.hpp"

namespace t3tune {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(HtmlReport, Base64MatchesTheRfc4648Vectors) {
  EXPECT_EQ(Base64Encode(""), "");
  EXPECT_EQ(Base64Encode("f"), "Zg==");
  EXPECT_EQ(Base64Encode("fo"), "Zm8=");
  EXPECT_EQ(Base64Encode("foo"), "Zm9v");
  EXPECT_EQ(Base64Encode("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64Encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64Encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64Encode(std::string("\xff\x00\x80", 3)), "/wCA");
}

TEST(HtmlReport, EscapesMarkup) { EXPECT_EQ(HtmlEscape("<a href=\"x\">&</a>"), "&lt;a href=&quot;x&quot;&gt;&amp;&lt;/a&gt;"); }

class HtmlReportPage : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("t3tune_html_report_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "plots");
    FigureSeries s{"sin", {}, {}};
    for (int i = 0; i <= 200; ++i) {
      s.x.push_back(0.05 * i);
      s.y.push_back(std::sin(0.05 * i));
    }
    report_.artefacts.push_back((dir_ / "plots" / "a.png").string());
    report_.artefacts.push_back((dir_ / "plots" / "b.png").string());
    WritePngFigure(report_.artefacts[0], {{"a", "t [s]", "y [m]", {s}}});
    WritePngFigure(report_.artefacts[1], {{"b", "t [s]", "y [m]", {s}}, {"c", "t [s]", "y [m]", {s}}}, 2);
    CsvTable t;
    t.AddColumn("type", {1, 2, 3});
    t.AddColumn("variance", {0, 0, 0});
    t.AddColumn("estimation_rmse_mean", {1.08, 0.41, 0.14});
    report_.artefacts.push_back((dir_ / "compare" / "table2.csv").string());
    WriteCsvAtomic(report_.artefacts.back(), t);
    report_.text = "Tuning: cost 5.79 -> 2.55 <&>\n";
    report_.default_cost = 5.79;
    report_.tuned_cost = 2.55;
    page_ = WriteHtmlReport(dir_.string(), report_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  MainJobReport report_;
  std::string page_;
};

TEST_F(HtmlReportPage, IsSelfContainedWithEveryArtefactLinked) {
  const std::string html = ReadText(page_);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  // Each <img> carries its PNG's bytes as a data URI (found by hand: std::regex recurses per character).
  const std::string prefix = "src=\"data:image/png;base64,";
  int images = 0;
  for (size_t at = html.find("<img "); at != std::string::npos; at = html.find("<img ", at + 1)) {
    const size_t src = html.find(prefix, at);
    ASSERT_NE(src, std::string::npos);
    const size_t begin = src + prefix.size(), end = html.find('"', begin);
    ASSERT_NE(end, std::string::npos);
    ASSERT_LT(static_cast<size_t>(images), 2u);
    const std::string expected = Base64Encode(ReadText(report_.artefacts[static_cast<size_t>(images)]));
    EXPECT_EQ(html.substr(begin, end - begin), expected) << "image " << images << " is not the PNG's bytes";
    ++images;
  }
  EXPECT_EQ(images, 2);
  for (const char* rel : {"plots/a.png", "plots/b.png", "compare/table2.csv", "report.html"}) {
    EXPECT_NE(html.find(std::string("<a href=\"") + rel + "\">"), std::string::npos) << rel;
  }
  EXPECT_NE(html.find("<td>0.41</td>"), std::string::npos) << "the Table 2 CSV is shown as a table";
  EXPECT_NE(html.find("estimation_rmse_mean [m/s]"), std::string::npos);
  EXPECT_NE(html.find("cost 5.79 -&gt; 2.55 &lt;&amp;&gt;"), std::string::npos) << "the printed report, escaped";
}

// Runs Chromium headless with the flags a CI root container needs; returns its exit status.
int Chromium(const fs::path& profile, const std::string& args, const fs::path& out, const fs::path& err) {
  const std::string cmd = "chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
                          "--disable-component-update --disable-sync --no-first-run --user-data-dir='" +
                          profile.string() + "' --enable-logging=stderr --v=0 " + args + " > '" + out.string() +
                          "' 2> '" + err.string() + "'";
  return std::system(cmd.c_str());
}

TEST_F(HtmlReportPage, RendersInHeadlessChromiumWithEveryImageDecoded) {
  ASSERT_EQ(std::system("command -v chromium > /dev/null"), 0)
      << "chromium is not installed (Debian package `chromium`; .ci/setup installs it)";
  // A copy of the page with a probe appended: after load it records how many images there are, how many did
  // not decode, and how many resources were fetched (a self-contained page fetches none).
  std::string html = ReadText(page_);
  const std::string probe =
      "<script>window.addEventListener('load', function () {"
      "var imgs = Array.prototype.slice.call(document.images);"
      "var bad = imgs.filter(function (i) { return !(i.complete && i.naturalWidth > 0); }).length;"
      "var fetched = performance.getEntriesByType('resource').length;"
      "var m = document.createElement('p'); m.id = 'probe';"
      "m.textContent = 'images=' + imgs.length + ' undecoded=' + bad + ' fetched=' + fetched;"
      "document.body.appendChild(m); });</script>\n";
  html.insert(html.rfind("</body>"), probe);
  WriteFileAtomic((dir_ / "probe.html").string(), html);

  const int dom_status = Chromium(dir_ / "profile1", "--virtual-time-budget=10000 --dump-dom 'file://" +
                                  (dir_ / "probe.html").string() + "'", dir_ / "dom.html", dir_ / "dom.err");
  ASSERT_EQ(dom_status, 0) << ReadText(dir_ / "dom.err");
  const std::string dom = ReadText(dir_ / "dom.html");
  EXPECT_NE(dom.find("<p id=\"probe\">images=2 undecoded=0 fetched=0</p>"), std::string::npos)
      << dom.substr(dom.size() > 600 ? dom.size() - 600 : 0);
  // Console messages (errors, warnings, logs) appear on stderr as "CONSOLE(line)"; the page has none.
  const std::string err = ReadText(dir_ / "dom.err");
  EXPECT_EQ(err.find(":CONSOLE"), std::string::npos) << err;

  const fs::path shot = dir_ / "screenshot.png";
  const int shot_status = Chromium(dir_ / "profile2", "--window-size=1200,2000 --screenshot='" + shot.string() +
                                   "' 'file://" + page_ + "'", dir_ / "shot.out", dir_ / "shot.err");
  ASSERT_EQ(shot_status, 0) << ReadText(dir_ / "shot.err");
  const std::string png = ReadText(shot);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_EQ(ReadText(dir_ / "shot.err").find(":CONSOLE"), std::string::npos);
}

}  // namespace
}  // namespace t3tune
