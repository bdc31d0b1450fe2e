"""The station: the typed scenario, the builder from it to a Diagram, the parts the arm and
hand benches share with it, faults and rates."""
