"""A Python client for hyselamd, the HySeLAM semantic-map server.

    from hyselam_client import Client
    with Client("127.0.0.1:50051") as client:
        place = client.place_at("office", 9.8, 9.9)
        print(place.name, client.route("office", "kitchen", "lab").instructions)

The generated stubs are importable as `hyselam.v1.*_pb2` for anything this
layer does not cover (`client.stub("PlaceService")`).
"""

from hyselam_client.client import Client, Error, Place, Route, Location, Reply

__all__ = ["Client", "Error", "Place", "Route", "Location", "Reply"]
