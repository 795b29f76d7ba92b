// Command lines of the C++ tools (boost::program_options): one parse with the usage line, --help
// made by the library from the option list, and the tools' exit codes (0 help, 2 usage error).
#pragma once

#include <boost/program_options.hpp>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace rgbd_people_tracking
{
namespace po = boost::program_options;

struct CommandLine
{
  std::string program;   // the tool's name, the prefix of its messages
  std::string usage;     // "usage: ..." lines
  std::string about;     // what the tool does, and its positional arguments (after the usage)
  std::string epilogue;  // after the option list (e.g. exit statuses); may be empty
  po::options_description options{"options", 110, 60};
  po::options_description positionals;  // hidden: named in `usage` and `about`
  po::positional_options_description positional_order;

  CommandLine(std::string program_name, std::string usage_text, std::string about_text, std::string epilogue_text = "")
      : program(std::move(program_name)),
        usage(std::move(usage_text)),
        about(std::move(about_text)),
        epilogue(std::move(epilogue_text))
  {
    options.add_options()("help,h", "print this help and exit");
  }

  // A positional argument (hidden from the option list): `count` of them, -1 for any number.
  template <typename T>
  void positional(const char* name, T* value, int count = 1)
  {
    positionals.add_options()(name, po::value<T>(value));
    positional_order.add(name, count);
  }

  [[noreturn]] void usageError(const std::string& message) const
  {
    std::cerr << program << ": " << message << "\n" << usage;
    std::exit(2);
  }

  // "--name VALUE" as "--name=VALUE" for each option that takes a value, so that a value starting
  // with '-' (a negative number: --ground -0.01,0.99,...) is its value, not another option.
  std::vector<std::string> joinOptionValues(int argc, char** argv) const
  {
    std::vector<std::string> args;
    for (int i = 1; i < argc; ++i)
    {
      const std::string arg = argv[i];
      const po::option_description* option =
          arg.size() > 2 && arg.compare(0, 2, "--") == 0 && arg.find('=') == std::string::npos
              ? options.find_nothrow(arg.substr(2), false)
              : nullptr;
      if (option && option->semantic()->max_tokens() > 0 && i + 1 < argc)
        args.push_back(arg + "=" + argv[++i]);
      else
        args.push_back(arg);
    }
    return args;
  }

  // Comma-separated finite numbers given to `option` (`shape` says what, e.g. "a,b,c,d"): `count`
  // of them, or with count 0 one or more; else a usage error naming the option.
  std::vector<double> numbers(const std::string& option, const std::string& text, std::size_t count,
                              const char* shape) const
  {
    std::vector<double> out;
    bool ok = true;
    std::stringstream ss(text);
    std::string item;
    while (ok && std::getline(ss, item, ','))
    {
      char* end = nullptr;
      const double v = std::strtod(item.c_str(), &end);
      ok = !item.empty() && *end == '\0' && std::isfinite(v);
      out.push_back(v);
    }
    if (!ok || (count ? out.size() != count : out.empty()) || text.empty() || text.back() == ',')
      usageError(option + " needs " + (count ? std::to_string(count) : std::string("one or more")) +
                 (count == 1 ? " number " : " comma-separated numbers ") + shape + ", got '" + text + "'");
    return out;
  }

  // Parses argv into the options' variables: --help prints the help and exits 0, a bad command line
  // (unknown option, missing value, a value not of the option's type, a missing required option)
  // prints the error and the usage and exits 2.
  po::variables_map parse(int argc, char** argv) const
  {
    po::options_description all;
    all.add(options).add(positionals);
    po::variables_map values;
    try
    {
      po::store(po::command_line_parser(joinOptionValues(argc, argv)).options(all).positional(positional_order).run(),
                values);
      if (values.count("help"))
      {
        std::cout << usage << about << "\n" << options << epilogue;
        std::exit(0);
      }
      po::notify(values);
    }
    catch (const po::error& e)
    {
      usageError(e.what());
    }
    return values;
  }
};
}  // namespace rgbd_people_tracking
