// Calibration file reading and the XML-frame convention (docs/calibration.md).
#include <catch2/catch.hpp>

#include <algorithm>

#include <numbers>

#include "kernels/calibration.h"
#include "kernels/errors.h"
#include "kernels/lattice.h"
#include "test_support.h"

using namespace plensim;
using Catch::Matchers::Contains;
using Catch::Matchers::EndsWith;

TEST_CASE("R5 calibration file is read field by field", "[calibration]") {
    const Calibration c = read_calibration_xml(test::data_path("r5_tree_Calibration.xml"));
    CHECK(c.offset_px.x == Approx(13.100938434498));
    CHECK(c.offset_px.y == Approx(-20.346443871728));
    CHECK(c.diameter_px == Approx(23.213624954224));
    CHECK(c.rotation_rad == Approx(1.570796370506));
    CHECK(c.lens_border_px == Approx(1.0));
    CHECK(c.lens_types[1].offset.y == Approx(1.0));
    CHECK(c.lens_types[2].depth_min == Approx(3.5));
    CHECK(c.lens_types[2].depth_max == Approx(100.0));
}

TEST_CASE("R5 lens (0,0) sits at the image centre plus offset with y flipped", "[calibration]") {
    const Calibration c = read_calibration_xml(test::data_path("r5_tree_Calibration.xml"));
    const LensLattice lattice(c, 512, 512);
    // ((W-1)/2 + offset.x, (H-1)/2 - offset.y) = (255.5 + 13.1009, 255.5 + 20.3464)
    CHECK(lattice.origin_px().x == Approx(268.600938434498));
    CHECK(lattice.origin_px().y == Approx(275.846443871728));
}

TEST_CASE("R5 lattice first axis points up in the image (rotation pi/2, y up)", "[calibration]") {
    const Calibration c = read_calibration_xml(test::data_path("r5_tree_Calibration.xml"));
    const LensLattice lattice(c, 512, 512);
    const Vec2 up = lattice.centre_px({1, 0}) - lattice.centre_px({0, 0});
    CHECK(up.x == Approx(0.0).margin(1e-5));
    CHECK(up.y == Approx(-23.213624954224));   // one pitch towards smaller image y
    const Vec2 second = lattice.centre_px({0, 1}) - lattice.centre_px({0, 0});
    // rotation + 60 deg = 150 deg: (cos 150, -sin 150) * d = (-20.10, -11.61)
    CHECK(second.x == Approx(-20.1036).epsilon(1e-4));
    CHECK(second.y == Approx(-11.6068).epsilon(1e-4));
}

TEST_CASE("R5 lens types follow the offsets of the file (types at (0,0), (0,1) and (0,-1) lens units)", "[calibration]") {
    const Calibration c = read_calibration_xml(test::data_path("r5_tree_Calibration.xml"));
    const LensLattice lattice(c, 512, 512);
    // lens_type 1 offset (0,1) lens units = one pitch along the first axis = lattice (1,0)
    CHECK(lattice.type_of({0, 0}) == 0);
    CHECK(lattice.type_of({1, 0}) == 1);
    CHECK(lattice.type_of({-1, 0}) == 2);
    // the 3-colouring: (0,1) differs from both (0,0) and (1,0), its neighbours
    CHECK(lattice.type_of({0, 1}) == 2);
    CHECK(lattice.type_of({1, 1}) == 0);
}

TEST_CASE("No two neighbouring lenses share a type", "[calibration]") {
    const Calibration c = read_calibration_xml(test::data_path("r5_tree_Calibration.xml"));
    const LensLattice lattice(c, 512, 512);
    const LatticeCoord dirs[6] = {{1, 0}, {0, 1}, {-1, 1}, {-1, 0}, {0, -1}, {1, -1}};
    for (int a = -5; a <= 5; ++a)
        for (int b = -5; b <= 5; ++b)
            for (const LatticeCoord d : dirs) CHECK(lattice.type_of({a, b}) != lattice.type_of({a + d.a, b + d.b}));
}

TEST_CASE("R5 bases pick i along the first axis and j at -60 deg", "[calibration]") {
    const Calibration c = read_calibration_xml(test::data_path("r5_tree_Calibration.xml"));
    const LensLattice lattice(c, 512, 512);
    // lens_base_x (0,1) = axis 0; lens_base_y (0.866, 0.5) is at 30 deg = rotation - 60 deg = lattice (1,-1)
    CHECK(lattice.index_of({1, 0}) == std::array<int, 2>{1, 0});
    CHECK(lattice.index_of({1, -1}) == std::array<int, 2>{0, 1});
    CHECK(lattice.index_of({0, 1}) == std::array<int, 2>{1, -1});
}

TEST_CASE("R29-style file (rotation ~0, lens_base_x = (-1,0)) gives a row-aligned lattice", "[calibration]") {
    const Calibration c = read_calibration_xml(test::data_path("r29_style_Calibration.xml"));
    const LensLattice lattice(c, 1000, 800);
    const Vec2 step = lattice.centre_px({1, 0}) - lattice.centre_px({0, 0});
    CHECK(step.x == Approx(34.86).epsilon(1e-4));
    CHECK(step.y == Approx(-34.86 * 0.0012).epsilon(1e-3));
    // lens_base_x = (-1, 0): i grows towards -x
    CHECK(lattice.index_of({-1, 0}) == std::array<int, 2>{1, 0});
    // type 1 at (0,0), type 0 at (1,0), type 2 at (-1,0)
    CHECK(lattice.type_of({0, 0}) == 1);
    CHECK(lattice.type_of({1, 0}) == 0);
    CHECK(lattice.type_of({-1, 0}) == 2);
    // lens (0,0) at ((W-1)/2 + offset.x, (H-1)/2 - offset.y) = (499.5 - 4.5, 399.5 - 7.25)
    CHECK(lattice.origin_px().x == Approx(495.0));
    CHECK(lattice.origin_px().y == Approx(392.25));
}

TEST_CASE("A base that is not a lattice direction is rejected", "[calibration]") {
    Calibration c = test::make_calibration(20.0, 0.0);
    c.lens_base_x = {0.7071, 0.7071};   // 45 deg: between the 0 and 60 deg directions
    c.source.file = "cal.xml";
    c.source.lens_base_x_line = 7;
    CHECK_THROWS_WITH(LensLattice(c, 200, 200), Contains("cal.xml:7") && Contains("lens_base_x"));
}

TEST_CASE("Parallel bases are rejected", "[calibration]") {
    Calibration c = test::make_calibration(20.0, 0.0);
    c.lens_base_y = c.lens_base_x * -1.0;
    CHECK_THROWS_WITH(LensLattice(c, 200, 200), Contains("parallel"));
}

TEST_CASE("Lens types in the same colour class are rejected", "[calibration]") {
    Calibration c = test::make_calibration(20.0, 0.0);
    c.lens_types[2].offset = {1.5, 0.8660254};   // lattice (1,1): class 0 like type 0
    CHECK_THROWS_WITH(LensLattice(c, 200, 200), Contains("3-colouring"));
}

TEST_CASE("A missing field is reported with file and line", "[calibration]") {
    const std::string xml = "<RayCalibData>\n  <offset><x>1</x><y>2</y></offset>\n  <rotation>0</rotation>\n</RayCalibData>\n";
    CHECK_THROWS_WITH(parse_calibration_xml_text(xml, "bad.xml"), Contains("bad.xml:1") && Contains("diameter"));
}

namespace {
// The calibration of a 20 px lens as XML, with the text `good` (which it must contain) replaced.
std::string calibration_xml_with(const std::string& good, const std::string& replacement) {
    std::string xml = calibration_to_xml_text(test::make_calibration(20.0, 0.0));
    REQUIRE(xml.find(good) != std::string::npos);
    return xml.replace(xml.find(good), good.size(), replacement);
}
// The same with its diameter's text replaced.
std::string with_diameter_text(const std::string& text) {
    return calibration_xml_with("<diameter units=\"pix\">20.000000000000</diameter>", "<diameter units=\"pix\">" + text + "</diameter>");
}
}  // namespace

TEST_CASE("A non-numeric field is reported with its line", "[calibration]") {
    CHECK_THROWS_WITH(parse_calibration_xml_text(with_diameter_text("abc"), "bad.xml"),
                      Contains("bad.xml:") && Contains("not a number"));
}

TEST_CASE("A number must be the whole text of its element: a decimal comma or a unit is an error, not a truncation", "[calibration]") {
    // sscanf-style parsing would read 20,5 as 20 and "20.5 px" as 20.5
    for (const char* text : {"20,5", "20.5 px", "20.5.1", "0x14"})
        CHECK_THROWS_WITH(parse_calibration_xml_text(with_diameter_text(text), "bad.xml"),
                          Contains("bad.xml:") && Contains("<diameter> is not a number: '" + std::string(text) + "'"));
}

TEST_CASE("A number split by a comment, a CDATA section or an element is an error, not its first part", "[calibration]") {
    // tinyxml2's GetText() is the first text node: each of these read as 17 (or 17.3) and ran.
    CHECK_THROWS_WITH(parse_calibration_xml_text(with_diameter_text("17<!-- note -->.3"), "bad.xml"),
                      EndsWith("element <diameter> must hold only its number (it is split in two by a comment or a CDATA section)"));
    CHECK_THROWS_WITH(parse_calibration_xml_text(with_diameter_text("17<![CDATA[.3]]>"), "bad.xml"),
                      EndsWith("element <diameter> must hold only its number (it is split in two by a comment or a CDATA section)"));
    CHECK_THROWS_WITH(parse_calibration_xml_text(with_diameter_text("17.3<unit>pix</unit>9"), "bad.xml"),
                      EndsWith("element <diameter> must hold only its number (it holds an element <unit>)"));
    // A CDATA section that is the whole text is the number, and a comment beside the number is none of it.
    CHECK(parse_calibration_xml_text(with_diameter_text("<![CDATA[20.5]]>"), "ok.xml").diameter_px == 20.5);
    CHECK(parse_calibration_xml_text(with_diameter_text("20.5<!-- px -->"), "ok.xml").diameter_px == 20.5);
    CHECK(parse_calibration_xml_text(with_diameter_text("\n  <!-- px -->20.5 "), "ok.xml").diameter_px == 20.5);
}

TEST_CASE("A calibration file with a second root element (two files run together) is an error naming its line", "[calibration]") {
    const std::string xml = calibration_to_xml_text(test::make_calibration(20.0, 0.0));
    const int lines = static_cast<int>(std::count(xml.begin(), xml.end(), '\n'));
    CHECK_THROWS_WITH(parse_calibration_xml_text(xml + xml, "twice.xml"),
                      "twice.xml:" + std::to_string(lines + 1) +
                          ": a second root element <RayCalibData> after <RayCalibData> (a calibration file holds one)");
}

TEST_CASE("A number may have surrounding white space, a sign and an exponent", "[calibration]") {
    CHECK(parse_calibration_xml_text(with_diameter_text(" 2.05e1\n"), "ok.xml").diameter_px == 20.5);
    CHECK(parse_calibration_xml_text(with_diameter_text("+20.5"), "ok.xml").diameter_px == 20.5);
}

TEST_CASE("A length given in millimetres is an error naming the element, its line and the unit", "[calibration]") {
    const std::string xml = calibration_xml_with("<diameter units=\"pix\">", "<diameter units=\"mm\">");
    // line 6: the root, then <offset> over four lines, then <diameter>
    CHECK_THROWS_WITH(parse_calibration_xml_text(xml, "bad.xml"),
                      Contains("bad.xml:6:") && Contains("<diameter> has units 'mm'; plensim needs it in pix"));
}

TEST_CASE("A length with its unit spelled out in words is an error, not read as pixels", "[calibration]") {
    for (const char* units : {"millimetre", "Millimeters", "micrometer", "microns", "metres", "inch"}) {
        INFO(units);
        const std::string xml = calibration_xml_with("<diameter units=\"pix\">", "<diameter units=\"" + std::string(units) + "\">");
        CHECK_THROWS_WITH(parse_calibration_xml_text(xml, "words.xml"),
                          "words.xml:6: element <diameter> has units '" + std::string(units) + "'; plensim needs it in pix");
    }
}

TEST_CASE("A lens-unit offset given in pixels is an error naming the lens type's offset", "[calibration]") {
    const std::string xml = calibration_xml_with("<offset units=\"lens\">", "<offset units=\"px\">");
    CHECK_THROWS_WITH(parse_calibration_xml_text(xml, "bad.xml"),
                      Contains("<lens_type id=0/offset> has units 'px'; plensim needs it in lens"));
}

TEST_CASE("A rotation given in degrees is converted to radians", "[calibration]") {
    // 90 deg = pi/2 rad, the R5 file's rotation
    const std::string xml = calibration_xml_with("<rotation units=\"rad\">0.000000000000</rotation>",
                                                 "<rotation units=\"deg\">90</rotation>");
    CHECK(parse_calibration_xml_text(xml, "deg.xml").rotation_rad == Approx(std::numbers::pi / 2.0));
}

TEST_CASE("A rotation given in milliradians is converted to radians", "[calibration]") {
    // 1570.796 mrad = 1.570796 rad, the R5 file's rotation to 6 digits
    const std::string xml = calibration_xml_with("<rotation units=\"rad\">0.000000000000</rotation>",
                                                 "<rotation units=\"mrad\">1570.796</rotation>");
    CHECK(parse_calibration_xml_text(xml, "mrad.xml").rotation_rad == Approx(1.570796));
}

TEST_CASE("A diameter given in milliradians is an error naming the unit it needs", "[calibration]") {
    const std::string xml = calibration_xml_with("<diameter units=\"pix\">", "<diameter units=\"mrad\">");
    CHECK_THROWS_WITH(parse_calibration_xml_text(xml, "bad.xml"), Contains("<diameter> has units 'mrad'; plensim needs it in pix"));
}

TEST_CASE("Other spellings of the format's units, and units the reader does not know, are read as the format's unit", "[calibration]") {
    CHECK(parse_calibration_xml_text(calibration_xml_with("<diameter units=\"pix\">", "<diameter units=\"pixels\">"),
                                     "ok.xml").diameter_px == 20.0);
    CHECK(parse_calibration_xml_text(calibration_xml_with("<diameter units=\"pix\">", "<diameter units=\"sensor\">"),
                                     "ok.xml").diameter_px == 20.0);
    CHECK(parse_calibration_xml_text(calibration_xml_with("<diameter units=\"pix\">", "<diameter>"), "ok.xml")
              .diameter_px == 20.0);
}

TEST_CASE("A lens type id other than one digit 0..2 is an error naming it", "[calibration]") {
    const std::string xml = calibration_xml_with("lens_type id=\"1\"", "lens_type id=\"1x\"");
    CHECK_THROWS_WITH(parse_calibration_xml_text(xml, "bad.xml"), Contains("bad.xml:") && Contains("id in 0..2, got '1x'"));
}

TEST_CASE("A lens type id padded with spaces is read as its digit", "[calibration]") {
    // id=" 1 " is the digit 1 with XML padding, as element text may be padded
    const Calibration c = parse_calibration_xml_text(calibration_xml_with("lens_type id=\"1\"", "lens_type id=\" 1 \""), "pad.xml");
    const Calibration plain = parse_calibration_xml_text(calibration_xml_with("lens_type id=\"1\"", "lens_type id=\"1\""), "plain.xml");
    CHECK(c.lens_types[1].offset.x == plain.lens_types[1].offset.x);
    CHECK(c.lens_types[1].offset.y == plain.lens_types[1].offset.y);
    CHECK_THROWS_WITH(parse_calibration_xml_text(calibration_xml_with("lens_type id=\"1\"", "lens_type id=\"   \""), "blank.xml"),
                      Contains("id in 0..2, got ''"));
}

TEST_CASE("A bad base in a file is reported with the file and the line of its element", "[calibration]") {
    std::string xml = calibration_to_xml_text(test::make_calibration(20.0, 0.0));
    // lens_base_x starts on line 10 of the written file (after offset, diameter, rotation, border, tcp)
    const std::string good = "<lens_base_x units=\"lens\">\n    <x>1.000000000000</x>\n    <y>0.000000000000</y>";
    REQUIRE(xml.find(good) != std::string::npos);
    xml.replace(xml.find(good), good.size(), "<lens_base_x units=\"lens\">\n    <x>0.7071</x>\n    <y>0.7071</y>");
    const Calibration c = parse_calibration_xml_text(xml, "bad.xml");
    CHECK_THROWS_WITH(LensLattice(c, 200, 200), Contains("bad.xml:10:") && Contains("lens_base_x"));
}

TEST_CASE("Malformed XML is reported", "[calibration]") {
    CHECK_THROWS_WITH(parse_calibration_xml_text("<RayCalibData><offset>", "x.xml"), Contains("x.xml") && Contains("malformed"));
}

TEST_CASE("Written calibration XML reads back identically", "[calibration]") {
    const Calibration c = test::make_calibration(34.86, 0.13, 1.5);
    const Calibration back = parse_calibration_xml_text(calibration_to_xml_text(c), "mem");
    CHECK(back.diameter_px == Approx(c.diameter_px));
    CHECK(back.rotation_rad == Approx(c.rotation_rad));
    CHECK(back.lens_types[1].offset.x == Approx(c.lens_types[1].offset.x));
    CHECK(back.lens_types[2].depth_max == Approx(100.0));
}

TEST_CASE("An element given twice is an error naming the second one's line", "[calibration]") {
    const std::string twice = "<diameter units=\"pix\">20.000000000000</diameter>";
    const std::string xml = calibration_xml_with(twice, twice + "\n  <diameter units=\"pix\">21</diameter>");
    const int second_line = static_cast<int>(std::count(xml.begin(), xml.begin() + static_cast<std::ptrdiff_t>(xml.find("21</diameter>")), '\n')) + 1;
    CHECK_THROWS_WITH(parse_calibration_xml_text(xml, "twice.xml"),
                      Catch::StartsWith("twice.xml:" + std::to_string(second_line) + ": element <diameter> appears twice"));
}

TEST_CASE("A rotation beyond 100 rad is an error, not a lattice", "[calibration]") {
    const std::string xml = calibration_xml_with("<rotation units=\"rad\">0.000000000000</rotation>", "<rotation units=\"rad\">1e300</rotation>");
    CHECK_THROWS_WITH(parse_calibration_xml_text(xml, "rot.xml"), Contains("rot.xml:") && Contains("expected an angle within +-100 rad"));
}

TEST_CASE("A number has at most one sign: '+-20.5' is an error, not -20.5", "[calibration]") {
    for (const char* text : {"+-20.5", "++20.5", "-+20.5", "--20.5"})
        CHECK_THROWS_WITH(parse_calibration_xml_text(with_diameter_text(text), "bad.xml"),
                          Contains("bad.xml:") && Contains("<diameter> is not a number: '" + std::string(text) + "'"));
}

TEST_CASE("A negative lens-type depth range is an error naming its min element's line", "[calibration]") {
    // Virtual depth is never negative; make_calibration gives type 0 [1, 3].
    const std::string xml = calibration_xml_with("<min>1.000000000000</min>\n      <max>3.000000000000</max>",
                                                 "<min>-100</min>\n      <max>-50</max>");
    const int min_line = static_cast<int>(std::count(xml.begin(), xml.begin() + static_cast<std::ptrdiff_t>(xml.find("<min>-100")), '\n')) + 1;
    CHECK_THROWS_WITH(parse_calibration_xml_text(xml, "neg.xml"),
                      "neg.xml:" + std::to_string(min_line) + ": element <lens_type id=0/depth_range/min> must be a virtual depth >= 0");
}

TEST_CASE("A lens-type depth range from 0 is read, as a camera may write one", "[calibration]") {
    const std::string xml = calibration_xml_with("<min>1.000000000000</min>\n      <max>3.000000000000</max>",
                                                 "<min>0</min>\n      <max>3.000000000000</max>");
    CHECK(parse_calibration_xml_text(xml, "zero.xml").lens_types[0].depth_min == 0.0);
}

namespace {
// The calibration of a 20 px lens with an XML declaration naming `encoding` and its diameter in
// units `units` (bytes as given).
std::string declared_calibration(const std::string& encoding, const std::string& units) {
    return "<?xml version=\"1.0\" encoding=\"" + encoding + "\"?>\n" +
           calibration_xml_with("<diameter units=\"pix\">", "<diameter units=\"" + units + "\">");
}
}  // namespace

TEST_CASE("A calibration declared ISO-8859-1 is read as Latin-1: its micrometre sign is a length, refused", "[calibration]") {
    // Byte 0xB5 is U+00B5 (µ) in Latin-1; read as UTF-8 it would be an unknown unit, taken as pixels.
    // Line 7: the declaration, the root, <offset> over four lines, then <diameter>.
    CHECK_THROWS_WITH(parse_calibration_xml_text(declared_calibration("ISO-8859-1", "\xB5m"), "latin1.xml"),
                      "latin1.xml:7: element <diameter> has units '\u00b5m'; plensim needs it in pix");
    CHECK_THROWS_WITH(parse_calibration_xml_text(declared_calibration("windows-1252", "\xB5m"), "cp1252.xml"),
                      Contains("has units '\u00b5m'"));
}

TEST_CASE("A calibration without an encoding declaration whose bytes are not UTF-8 is read as Latin-1", "[calibration]") {
    // Byte 0xB5 alone is no UTF-8 sequence, so the file cannot be UTF-8; as Latin-1 it is µ, and the
    // metric length is refused instead of being taken as pixels. Line 6: the root, <offset> over
    // four lines, then <diameter>.
    const std::string xml = calibration_xml_with("<diameter units=\"pix\">", "<diameter units=\"\xB5m\">");
    CHECK_THROWS_WITH(parse_calibration_xml_text(xml, "ansi.xml"),
                      "ansi.xml:6: element <diameter> has units '\u00b5m'; plensim needs it in pix");
}

TEST_CASE("A calibration declared UTF-8 with a byte that is not UTF-8 is an error naming its line", "[calibration]") {
    CHECK_THROWS_WITH(parse_calibration_xml_text(declared_calibration("UTF-8", "\xB5m"), "mislabelled.xml"),
                      "mislabelled.xml:7: is marked UTF-8 but byte 0xB5 is not UTF-8; declare its real encoding or save it as UTF-8");
    // A byte-order mark marks the file UTF-8 as well (line 6: no declaration).
    const std::string marked = "\xEF\xBB\xBF" + calibration_xml_with("<diameter units=\"pix\">", "<diameter units=\"\xB5m\">");
    CHECK_THROWS_WITH(parse_calibration_xml_text(marked, "bom.xml"), Contains("bom.xml:6: is marked UTF-8 but byte 0xB5"));
}

TEST_CASE("A calibration with the UTF-8 byte-order mark that declares Latin-1 is an error naming both", "[calibration]") {
    CHECK_THROWS_WITH(parse_calibration_xml_text("\xEF\xBB\xBF" + declared_calibration("ISO-8859-1", "pix"), "both.xml"),
                      "both.xml:1: starts with the UTF-8 byte-order mark but declares encoding 'ISO-8859-1'; save it as UTF-8 with a matching declaration");
}

TEST_CASE("A calibration in UTF-8 with its micrometre sign is refused as a length", "[calibration]") {
    // U+00B5 in UTF-8 is C2 B5, and U+03BC (Greek mu) CE BC: both are spellings of the micrometre.
    for (const char* units : {"\xC2\xB5m", "\xCE\xBCm"})
        CHECK_THROWS_WITH(parse_calibration_xml_text(declared_calibration("utf-8", units), "utf8.xml"),
                          Contains("utf8.xml:7: element <diameter> has units"));
}

TEST_CASE("A calibration declared latin1 with a windows-1252 dash in a comment reads as its values", "[calibration]") {
    std::string xml = declared_calibration("latin1", "pix");
    xml.insert(xml.find("<RayCalibData"), "<!-- R5 \x96 lab copy -->\n");   // 0x96: an en dash in windows-1252
    CHECK(parse_calibration_xml_text(xml, "dash.xml").diameter_px == 20.0);
}

TEST_CASE("A UTF-16 calibration is an error saying to save it as UTF-8", "[calibration]") {
    const std::string utf8 = calibration_to_xml_text(test::make_calibration(20.0, 0.0));
    std::string le("\xFF\xFE", 2), be("\xFE\xFF", 2), no_bom;
    for (const char c : utf8) {
        le += {c, '\0'};
        be += {'\0', c};
        no_bom += {c, '\0'};
    }
    for (const std::string& text : {le, be, no_bom})
        CHECK_THROWS_WITH(parse_calibration_xml_text(text, "u16.xml"), "u16.xml: is UTF-16; save it as UTF-8");
}

TEST_CASE("A calibration declared in an encoding other than UTF-8 or Latin-1 is an error naming it", "[calibration]") {
    CHECK_THROWS_WITH(parse_calibration_xml_text(declared_calibration("Shift_JIS", "pix"), "sjis.xml"),
                      "sjis.xml:1: the XML declaration names encoding 'Shift_JIS'; plensim reads UTF-8, ISO-8859-1 or windows-1252: save it as UTF-8");
    CHECK(parse_calibration_xml_text(declared_calibration("utf-8", "pix"), "utf8.xml").diameter_px == 20.0);
}

TEST_CASE("Malformed XML is an error in a reader's words, naming the line and the element", "[calibration]") {
    // line 2 closes <offset> with </offse>
    CHECK_THROWS_WITH(parse_calibration_xml_text("<RayCalibData>\n <offset><x>1</x></offse>\n", "bad.xml"),
                      "bad.xml:2: malformed XML: an end tag that does not match its start tag (in <offset>)");
    // a file cut inside an attribute's value
    CHECK_THROWS_WITH(parse_calibration_xml_text("<RayCalibData>\n <diameter units=\"pi", "cut.xml"),
                      "cut.xml:2: malformed XML: an attribute that does not parse (cut short, or a missing quote) (in <diameter>)");
    CHECK_THROWS_WITH(parse_calibration_xml_text("", "empty.xml"), "empty.xml: malformed XML: the file holds no element");
}

TEST_CASE("A diameter too small for a lens is said with its own digits, not std::to_string's six decimals", "[calibration]") {
    // 1e-300 was said as "got 0.000000".
    CHECK_THROWS_WITH(parse_calibration_xml_text(with_diameter_text("1e-300"), "bad.xml"), EndsWith("diameter must be >= 2 px, got 1e-300"));
}

TEST_CASE("A lens border that leaves micro-images under half a pixel in radius is warned of: no candidate can match", "[calibration]") {
    // d_L = 2 px, b_mu = 0.6 px: r_L - b_mu = 0.4 px (Eq. 12), each disc its centre pixel at most,
    // while every candidate lies at least 1 px from its target's centre (Eq. 15, k >= 1)
    Calibration c;
    c.diameter_px = 2.0;
    c.lens_border_px = 0.6;
    c.source.lens_border_line = 7;
    CHECK_THAT(calibration_warning(c, "cam.xml"), Catch::Matchers::StartsWith("cam.xml:7: lens_border 0.6 px leaves micro-images of "
                                                                           "radius r_L - b_mu = 0.4 px") &&
                                                      Contains("the depth map will be empty"));
    c.lens_border_px = 0.5;   // radius 0.5: the disc may hold a candidate's pixel; no warning
    CHECK(calibration_warning(c, "cam.xml").empty());
}

TEST_CASE("A frame shorter than two micro-images fits when it holds the valid pixels of several", "[calibration]") {
    // 16 px lenses on a 200 x 30 strip: one row of about 12 whole micro-images along x.
    const Calibration c = test::make_calibration(16.0, 0.0, 1.0);
    CHECK(calibration_misfit(c, 200, 30).what.empty());
}

TEST_CASE("A frame that holds the valid pixels of one micro-image only is refused: no pixel has another to be matched in", "[calibration]") {
    // 20 px lenses, lens (0,0) at the centre (9.5, 9.5) of a 20 x 20 frame, border 4 px: usable
    // radius 6 px (Eq. 12). The nearest neighbours' centres lie 20 px away, at least 7.8 px beyond
    // the frame's nearest pixel (the 60-degree ones, beyond its corners), so none of theirs is valid.
    const Calibration c = test::make_calibration(20.0, 0.0, 4.0);
    CHECK(calibration_misfit(c, 20, 20).what ==
          "diameter 20 px leaves the 20x20 image with the valid pixels of one micro-image: no pixel has another micro-image to be matched in");
    // with a 2 px border (radius 8) the 60-degree neighbours' discs reach the corners
    CHECK(calibration_misfit(test::make_calibration(20.0, 0.0, 2.0), 20, 20).what.empty());
}

TEST_CASE("A micro-image larger than the frame's shorter side is refused", "[calibration]") {
    CHECK(calibration_misfit(test::make_calibration(31.0, 0.0, 1.0), 200, 30).what ==
          "diameter 31 px is more than the 200x30 image's shorter side: no micro-image fits in it");
}

namespace {
// `c` with its bases given unturned, in the lattice's own frame: (1, 0) and (0.5, 0.866) whatever
// the rotation; with `offsets` its type offsets too (type 1 one lens along the first axis, type 2
// one lens back).
Calibration with_unturned_bases(Calibration c, bool offsets) {
    c.lens_base_x = {1.0, 0.0};
    c.lens_base_y = {0.5, std::sqrt(3.0) / 2.0};
    if (offsets) {
        c.lens_types[1].offset = {1.0, 0.0};
        c.lens_types[2].offset = {-1.0, 0.0};
    }
    return c;
}
}  // namespace

TEST_CASE("Bases and type offsets given unturned, in the lattice's own frame, describe the lattice turned ones do", "[calibration]") {
    // A lattice at 29 deg: the turned file (the R5's convention) has lens_base_x at 29 deg and type
    // 1 one lens along it; the unturned file gives (1, 0), (0.5, 0.866) and type 1 at (1, 0)
    // whatever the rotation. 29 deg is 19 deg from 0 and 31 from 60: only the unturned reading fits.
    const double rotation = 29.0 * std::numbers::pi / 180.0;
    const Calibration turned = test::make_calibration(20.0, rotation);
    const LensLattice a(turned, 200, 200), b(with_unturned_bases(turned, true), 200, 200);
    CHECK(b.type_of({1, 0}) == 1);   // one lens along the first axis
    CHECK(b.type_of({-1, 0}) == 2);
    for (int p = -3; p <= 3; ++p)
        for (int q = -3; q <= 3; ++q) {
            CHECK(a.type_of({p, q}) == b.type_of({p, q}));
            CHECK(a.index_of({p, q}) == b.index_of({p, q}));
        }
}

TEST_CASE("Near a multiple of 60 degrees, where both readings fit, the bases are read turned", "[calibration]") {
    // rotation 63 deg with lens_base_x (1, 0): 63 deg before the first axis, 3 deg from the
    // direction at -60 deg, (1, -1), so i runs along it; lens_base_y (0.5, 0.866) at 60 deg is the
    // first axis, (1, 0). Type 1's offset (1, 0) in the XML frame is lattice point (1, -1).
    const double rotation = 63.0 * std::numbers::pi / 180.0;
    const LensLattice lattice(with_unturned_bases(test::make_calibration(20.0, rotation), true), 200, 200);
    CHECK(lattice.index_of({1, -1}) == std::array<int, 2>{1, 0});
    CHECK(lattice.index_of({1, 0}) == std::array<int, 2>{0, 1});
    CHECK(lattice.type_of({1, -1}) == 1);
}

TEST_CASE("A base that fits the lattice neither turned nor unturned is refused naming its line", "[calibration]") {
    // 45 deg on a lattice at 29 deg: 16 deg from its first axis turned, 15 deg from 60 unturned
    const double rotation = 29.0 * std::numbers::pi / 180.0;
    Calibration c = test::make_calibration(20.0, rotation);
    c.lens_base_x = {std::sqrt(0.5), std::sqrt(0.5)};
    c.source.file = "cal.xml";
    c.source.lens_base_x_line = 7;
    CHECK_THROWS_WITH(LensLattice(c, 200, 200),
                      "cal.xml:7: lens_base_x is not a direction of the lattice given by rotation, turned by it or not (within 10 degrees)");
}

TEST_CASE("Bases given unturned with type offsets given turned still give the turned file's lens types", "[calibration]") {
    // A file that mixes the frames: at 29 deg the turned offsets are no lattice points when turned
    // once more (29 deg away: 0.5 lens off), so they are read as given
    const double rotation = 29.0 * std::numbers::pi / 180.0;
    const Calibration turned = test::make_calibration(20.0, rotation);
    const LensLattice a(turned, 200, 200), b(with_unturned_bases(turned, false), 200, 200);
    for (int p = -3; p <= 3; ++p)
        for (int q = -3; q <= 3; ++q) CHECK(a.type_of({p, q}) == b.type_of({p, q}));
}
