// summary.json: a run's key results and what produced them. A small ordered
// JSON object writer (values: numbers, strings, booleans, arrays, objects).
#ifndef clbc_io_summary_h
#define clbc_io_summary_h

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace clbc::io
{
  class Json
  {
  public:
    Json &
    set(const std::string &key, double value);
    Json &
    set(const std::string &key, int value);
    Json &
    set(const std::string &key, unsigned int value);
    Json &
    set(const std::string &key, bool value);
    Json &
    set(const std::string &key, const std::string &value);
    Json &
    set(const std::string &key, const char *value);
    Json &
    set(const std::string &key, const std::vector<double> &values);
    Json &
    set(const std::string &key, const std::vector<std::string> &values);
    /// A nested object, created on first use.
    Json &
    object(const std::string &key);

    std::string
    dump(int indent = 0) const;

  private:
    // key, and either a ready JSON text or a nested object
    struct Item
    {
      std::string           key;
      std::string           text;
      std::unique_ptr<Json> child;
    };
    std::vector<Item> items;
    Item &
    slot(const std::string &key);
  };

  std::string
  json_string(const std::string &s);
} // namespace clbc::io

#endif
