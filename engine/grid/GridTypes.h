// Grid cells and the four moves of the maze world (paper, section 2.2).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace coopdyna {

struct Cell {
    int row = 0;
    int col = 0;
    friend constexpr bool operator==(Cell, Cell) = default;
};

// Our convention: Up is towards row 0 (drawn at the top), Down towards higher rows. The paper's
// transformation is written here in terms of neighbour() and opposite(), so it does not depend on
// it.
enum class Action : std::uint8_t { Left = 0, Right = 1, Up = 2, Down = 3 };
inline constexpr int kActionCount = 4;
inline constexpr std::array<Action, kActionCount> kAllActions{Action::Left, Action::Right,
                                                              Action::Up, Action::Down};

constexpr int index(Action a) {
    return static_cast<int>(a);
}

constexpr Action opposite(Action a) {
    switch (a) {
    case Action::Left:
        return Action::Right;
    case Action::Right:
        return Action::Left;
    case Action::Up:
        return Action::Down;
    case Action::Down:
        return Action::Up;
    }
    return a;
}

constexpr Cell neighbour(Cell c, Action a) {
    switch (a) {
    case Action::Left:
        return {c.row, c.col - 1};
    case Action::Right:
        return {c.row, c.col + 1};
    case Action::Up:
        return {c.row - 1, c.col};
    case Action::Down:
        return {c.row + 1, c.col};
    }
    return c;
}

constexpr std::string_view actionName(Action a) {
    switch (a) {
    case Action::Left:
        return "left";
    case Action::Right:
        return "right";
    case Action::Up:
        return "up";
    case Action::Down:
        return "down";
    }
    return "?";
}

std::optional<Action> actionFromName(std::string_view name);

// The action that leads from `from` to the adjacent cell `to`, if they are neighbours.
std::optional<Action> actionBetween(Cell from, Cell to);

// Row-major rectangle of cells; converts between cells and dense indices.
class GridShape {
public:
    constexpr GridShape() = default;
    constexpr GridShape(int rows, int cols) : rows_(rows), cols_(cols) {}
    constexpr int rows() const { return rows_; }
    constexpr int cols() const { return cols_; }
    constexpr int cellCount() const { return rows_ * cols_; }
    constexpr bool contains(Cell c) const {
        return c.row >= 0 && c.col >= 0 && c.row < rows_ && c.col < cols_;
    }
    constexpr int indexOf(Cell c) const { return c.row * cols_ + c.col; }
    constexpr Cell cellAt(int i) const { return {i / cols_, i % cols_}; }
    friend constexpr bool operator==(GridShape, GridShape) = default;

private:
    int rows_ = 0;
    int cols_ = 0;
};

} // namespace coopdyna
