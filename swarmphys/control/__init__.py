"""How bodies are driven: the disc robots' drives (`drives.Controller`: goals, the straight test
drive, the wall follower, pushes, routes home; their thresholds in `rules`, how a drive ended in
`result`) and the car of the dispatch (`car_law`, the follower `car_follow`, and `car_kinematic`,
the car on an empty floor)."""
